#!/usr/bin/env bash
# The asymmetric pair through one pitch in both senses (issue 12, README "Mesh cycle"):
# data/pairs/asymmetric_35_20_cycle.toml with the 20 deg flanks driving (right) and the 35 deg
# flanks driving (left, run as the mirror image), 14 positions each, one ccx thread, at nice 10.
# Planned (gearquad cycle --plan), the two senses' ccx tasks run side by side in a spread order
# (so that a run stopped early still covers the pitch), then collected (gearquad cycle --collect).
#   bash scripts/cycle_sense.sh [plan|run|collect|all] [GEARQUAD] [OUT]
set -eu
phase=${1:-all}
gq=${2:-build/gearquad}
out=${3:-out/sense}
job=data/pairs/asymmetric_35_20_cycle.toml
order="0 13 7 3 10 5 12 1 8 4 11 2 9 6"   # spread over the pitch
if [[ $phase == plan || $phase == all ]]; then
  for s in right left; do
    "$gq" cycle "$job" -o "$out/cycle_$s" --positions 14 --jobs 1 --threads 1 --driving-flanks "$s" --plan
  done
fi
if [[ $phase == run || $phase == all ]]; then
  for s in right left; do
    (
      for i in $order; do
        d=$(printf "%s/cycle_%s/pos_%03d" "$out" "$s" "$i")
        [[ -s $d/model.frd && -s $d/model.dat ]] && grep -q "Job finished" "$d/ccx.log" 2>/dev/null && continue
        line=$(sed -n "$((i + 1))p" "$out/cycle_$s/tasks.txt")
        nice -n 10 bash -c "$line" || echo "position $i ($s) failed: see $d/ccx.log" >&2
      done
    ) &
  done
  wait
fi
if [[ $phase == collect || $phase == all ]]; then
  for s in right left; do
    "$gq" cycle --collect "$out/cycle_$s" > "$out/cycle_$s.summary.txt" || true
    cat "$out/cycle_$s.summary.txt"
  done
fi
