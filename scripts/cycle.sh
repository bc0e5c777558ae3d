#!/usr/bin/env bash
# The long mesh cycle (issue 12): the paper's pair (data/paper_pair.toml) and its tip-relieved
# version (data/pairs/tip_relief.toml, scripts/make_tip_relief.py) at 24 positions over one pitch
# and a margin, every position refined at its contacts and solved with CalculiX; then the figures
# the README quotes (out/cycle/summary_NAME.md, compare.md) and the pictures as PNG (docs/cycle_*.png,
# docs/cycle_tip_relief_*.png and the side-by-side docs/cycle_compare_*.png with --docs).
#   bash scripts/cycle.sh [--jobs N] [--positions N] [--only paper|tip_relief] [--docs] [--out DIR]
#                         [-- extra cycle options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gq=${GEARQUAD:-$root/build/gearquad}
out=$root/out/cycle
jobs=2
positions=24
docs=0
only=
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=$2; shift 2 ;;
    --positions) positions=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --docs) docs=1; shift ;;
    --only) only=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "cycle.sh: unknown argument $1" >&2; exit 1 ;;
  esac
done
[ -x "$gq" ] || { echo "cycle.sh: build first (cmake --build build), or set GEARQUAD" >&2; exit 1; }
mkdir -p "$out"
run_case() { # name job
  local name=$1 job=$2 start
  start=$(date +%s)
  "$gq" cycle "$job" -o "$out/$name" --positions "$positions" --jobs "$jobs" "${extra[@]}" || echo "cycle.sh: $name: some positions failed" >&2
  echo "cycle.sh: $name: wall $(( $(date +%s) - start )) s" >&2
  python3 - "$out/$name/cycle.json" > "$out/summary_$name.md" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
s, sm, iso, t = c["setup"], c["summary"], c["stiffness_iso6336"], c["timing"]
ok = [p for p in c["positions"] if p["ok"]]
print(f"positions {s['positions']} (failed {sm['failed_positions']}), step {s['step_deg']:.4f} deg, section {s['section_teeth']} teeth, contact ratio {s['contact_ratio']:.4f}")
print(f"single contact (geometry): from roll {s['single_contact_begin_roll_deg']} (LPSTC, r1 = {s['lpstc_radius1_mm']:.3f} mm) to {s['single_contact_end_roll_deg']} deg (HPSTC, r1 = {s['hpstc_radius1_mm']:.3f} mm)")
print(f"wall {t['wall_s']:.1f} s with {t['jobs']} jobs: {t['per_position_wall_s']:.1f} s per position; meshing + model {t['model_s_sum']:.1f} s, ccx {t['ccx_s_sum']:.1f} s (sums over positions; share of meshing {100*t['model_s_sum']/(t['model_s_sum']+t['ccx_s_sum']):.1f} %)")
print(f"loaded TE peak-to-peak {sm['te_loaded_peak_to_peak_um']:.3f} um ({sm['te_loaded_peak_to_peak_urad']:.1f} urad of gear 2), mean {sm['te_loaded_mean_um']:.3f} um; unloaded TE peak-to-peak {sm['te_unloaded_peak_to_peak_um']:.2e} um")
f = lambda v, fmt: "n/a" if v is None else format(v, fmt)
print(f"mesh stiffness FE: single {f(iso['fe_single'], '.2f')}, mean over one pitch {f(iso['fe_mean'], '.2f')} N/(mm um); ISO 6336-1 c' {f(iso['c_prime'], '.2f')} (c_th {f(iso['c_th'], '.2f')}), c_gamma_alpha {f(iso['c_gamma_alpha'], '.2f')}" + (" (n/a: teeth from points)" if iso['c_prime'] is None else f": FE single {100*iso['fe_single_vs_c_prime']:+.1f} % vs c', {100*iso['fe_single_vs_c_th']:+.1f} % vs c_th; FE mean {100*iso['fe_mean_vs_c_gamma_alpha']:+.1f} % vs c_gamma_alpha"))
print(f"open contact pairs up to {1000*s.get('open_contact_gap_mm', 0):.1f} um of unloaded gap")
print(f"largest torque balance error {100*sm['max_torque_balance_error']:.3f} %, largest |sum of torque shares - 1| {100*sm['max_torque_share_sum_error']:.2f} %")
print()
print("| pos | roll deg | pairs | unloaded gaps um | torque shares | TE loaded um | k N/(mm um) | p_max / Hertz MPa | root stress G1 / G2 MPa | elements | ccx s |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for p in ok:
    sh = " / ".join(f"{q['torque_share']:.3f}" for q in p["pairs"])
    gp = " / ".join(f"{q.get('unloaded_gap_um', 0):.2f}" for q in p["pairs"])
    pm = " / ".join(f"{q['p_max_MPa']:.0f} ({q['hertz_p_max_MPa'] or float('nan'):.0f})" for q in p["pairs"])
    rs = " / ".join(f"{q['fillet_max_principal1_MPa'] or float('nan'):.0f}, {q['fillet_max_principal2_MPa'] or float('nan'):.0f}" for q in p["pairs"])
    print(f"| {p['index']} | {p['roll_deg']:.2f} | {len(p['pairs'])} | {gp} | {sh} | {p['te_loaded_um']:.3f} | {p['mesh_stiffness_N_per_mm_um']:.2f} | {pm} | {rs} | {p['elements'][0]} | {p['seconds_ccx']:.1f} |")
PY
  cat "$out/summary_$name.md"
}
if [ -z "$only" ] || [ "$only" = paper ]; then run_case paper "$root/data/paper_pair.toml"; fi
if [ -z "$only" ] || [ "$only" = tip_relief ]; then run_case tip_relief "$root/data/pairs/tip_relief.toml"; fi
if [ -f "$out/paper/cycle.json" ] && [ -f "$out/tip_relief/cycle.json" ]; then
  python3 "$root/scripts/cycle_compare.py" "$out/paper/cycle.json" "$out/tip_relief/cycle.json" --out "$out" > "$out/compare.md"
  cat "$out/compare.md"
fi
if [ "$docs" = 1 ]; then
  for w in te load_share contact_pressure root_stress mesh_stiffness; do
    if [ -f "$out/paper/cycle_$w.svg" ]; then rsvg-convert -w 780 "$out/paper/cycle_$w.svg" -o "$root/docs/cycle_$w.png"; fi
    if [ -f "$out/tip_relief/cycle_$w.svg" ]; then rsvg-convert -w 780 "$out/tip_relief/cycle_$w.svg" -o "$root/docs/cycle_tip_relief_$w.png"; fi
  done
  for w in te load_share; do
    if [ -f "$out/cycle_compare_$w.svg" ]; then rsvg-convert -w 780 "$out/cycle_compare_$w.svg" -o "$root/docs/cycle_compare_$w.png"; fi
  done
fi
