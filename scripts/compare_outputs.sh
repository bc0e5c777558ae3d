#!/usr/bin/env bash
# Before/after comparison of gearquad's outputs: runs two binaries on the same jobs and compares
# every file they write byte for byte, report.json after removing what changes from run to run
# (timing_s, every "seconds", gearquad_version; stdout with the
# output directory's name replaced). For speed work: the outputs must not change.
#
# Usage: scripts/compare_outputs.sh OLD_GEARQUAD NEW_GEARQUAD [WORKDIR]
#   Jobs: data/*.toml and data/pairs/*.toml; `mesh` (default binary outputs and --ascii, both gears
#   of a pair) and `model` (CalculiX dialect) for every pair job. Exit status 1 when any differ.
set -u
old=$(readlink -f "$1"); new=$(readlink -f "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
cd "$root"
strip_json() { # report.json without its run-dependent keys
  python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
def strip(o):
    if isinstance(o, dict):
        for k in ("timing_s", "gearquad_version", "seconds"):
            o.pop(k, None)
        for v in o.values():
            strip(v)
    elif isinstance(o, list):
        for v in o:
            strip(v)
strip(r)
print(json.dumps(r, indent=1, sort_keys=True))
PY
}
fail=0 runs=0
run_case() { # name, then the gearquad arguments after the binary (-o DIR appended)
  local name=$1; shift
  local rc_old rc_new
  "$old" "$@" -o "$work/old/$name" >"$work/old.$name.out" 2>"$work/old.$name.err"; rc_old=$?
  "$new" "$@" -o "$work/new/$name" >"$work/new.$name.out" 2>"$work/new.$name.err"; rc_new=$?
  runs=$((runs + 1))
  if [ "$rc_old" != "$rc_new" ]; then echo "DIFF $name: exit status $rc_old -> $rc_new"; fail=1; return; fi
  if [ "$rc_old" != 0 ]; then
    cmp -s "$work/old.$name.err" "$work/new.$name.err" || { echo "DIFF $name: error message"; fail=1; }
    echo "same $name (fails in both: $(head -c 120 "$work/old.$name.err"))"; return
  fi
  local bad=0
  for f in $(cd "$work/old/$name" && ls); do
    if [ ! -f "$work/new/$name/$f" ]; then echo "DIFF $name/$f: missing in new"; bad=1; continue; fi
    if [ "$f" = report.json ]; then
      diff <(strip_json "$work/old/$name/$f") <(strip_json "$work/new/$name/$f") >"$work/$name.json.diff" ||
        { echo "DIFF $name/report.json (see $work/$name.json.diff)"; bad=1; }
    else
      cmp -s "$work/old/$name/$f" "$work/new/$name/$f" || { echo "DIFF $name/$f"; bad=1; }
    fi
  done
  for f in $(cd "$work/new/$name" && ls); do
    [ -f "$work/old/$name/$f" ] || { echo "DIFF $name/$f: only in new"; bad=1; }
  done
  # stdout carries the element counts; stderr may carry timings (progress), so only stdout.
  cmp -s <(sed "s#$work/old/#DIR/#g" "$work/old.$name.out") <(sed "s#$work/new/#DIR/#g" "$work/new.$name.out") ||
    { echo "DIFF $name: stdout"; bad=1; }
  [ $bad = 0 ] && echo "same $name ($(cd "$work/new/$name" && ls | tr '\n' ' '))" || fail=1
}
rm -rf "$work/old" "$work/new"
for job in data/*.toml data/pairs/*.toml; do
  n=$(basename "$job" .toml)
  run_case "$n.mesh" mesh "$job" -q
  run_case "$n.mesh_ascii" mesh "$job" --ascii -q
  if grep -q '^\[gear2\]' "$job"; then
    run_case "$n.mesh_g2" mesh "$job" --gear 2 -q
    run_case "$n.model" model "$job" -q
  fi
done
# The paper's pair with the Argyris method and an explicit nseg (other code paths).
run_case paper.model_argyris model data/paper_pair.toml --method argyris -q
run_case paper.mesh_nseg8 mesh data/paper_pair.toml --nseg 8 --compare argyris -q
echo "$runs runs, outputs in $work: $([ $fail = 0 ] && echo all identical || echo SOME DIFFER)"
exit $fail
