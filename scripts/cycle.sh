#!/usr/bin/env bash
# The long mesh cycle (issue 12): the paper's pair at 24 positions over one pitch and a margin,
# every position refined at its contacts and solved with CalculiX; then the figures the README
# quotes (out/cycle/summary.md) and the pictures as PNG (docs/cycle_*.png with --docs).
#   bash scripts/cycle.sh [--jobs N] [--positions N] [--docs] [--out DIR] [-- extra cycle options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gq=${GEARQUAD:-$root/build/gearquad}
out=$root/out/cycle
jobs=2
positions=24
docs=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=$2; shift 2 ;;
    --positions) positions=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --docs) docs=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "cycle.sh: unknown argument $1" >&2; exit 1 ;;
  esac
done
[ -x "$gq" ] || { echo "cycle.sh: build first (cmake --build build), or set GEARQUAD" >&2; exit 1; }
mkdir -p "$out"
start=$(date +%s)
"$gq" cycle "$root/data/paper_pair.toml" -o "$out/paper" --positions "$positions" --jobs "$jobs" "${extra[@]}"
echo "cycle.sh: wall $(( $(date +%s) - start )) s" >&2
python3 - "$out/paper/cycle.json" > "$out/summary.md" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
s, sm, iso, t = c["setup"], c["summary"], c["stiffness_iso6336"], c["timing"]
ok = [p for p in c["positions"] if p["ok"]]
print(f"positions {s['positions']} (failed {sm['failed_positions']}), step {s['step_deg']:.4f} deg, section {s['section_teeth']} teeth, contact ratio {s['contact_ratio']:.4f}")
print(f"single contact (geometry): from roll {s['single_contact_begin_roll_deg']} (LPSTC, r1 = {s['lpstc_radius1_mm']:.3f} mm) to {s['single_contact_end_roll_deg']} deg (HPSTC, r1 = {s['hpstc_radius1_mm']:.3f} mm)")
print(f"wall {t['wall_s']:.1f} s with {t['jobs']} jobs: {t['per_position_wall_s']:.1f} s per position; meshing + model {t['model_s_sum']:.1f} s, ccx {t['ccx_s_sum']:.1f} s (sums over positions; share of meshing {100*t['model_s_sum']/(t['model_s_sum']+t['ccx_s_sum']):.1f} %)")
print(f"loaded TE peak-to-peak {sm['te_loaded_peak_to_peak_um']:.3f} um ({sm['te_loaded_peak_to_peak_urad']:.1f} urad of gear 2), mean {sm['te_loaded_mean_um']:.3f} um; unloaded TE peak-to-peak {sm['te_unloaded_peak_to_peak_um']:.2e} um")
print(f"mesh stiffness FE: single {iso['fe_single']:.2f}, mean over one pitch {iso['fe_mean']:.2f} N/(mm um); ISO 6336-1 c' {iso['c_prime']:.2f} (c_th {iso['c_th']:.2f}), c_gamma_alpha {iso['c_gamma_alpha']:.2f}: FE single {100*iso['fe_single_vs_c_prime']:+.1f} % vs c', {100*iso['fe_single_vs_c_th']:+.1f} % vs c_th; FE mean {100*iso['fe_mean_vs_c_gamma_alpha']:+.1f} % vs c_gamma_alpha")
print(f"largest torque balance error {100*sm['max_torque_balance_error']:.3f} %, largest |sum of torque shares - 1| {100*sm['max_torque_share_sum_error']:.2f} %")
print()
print("| pos | roll deg | pairs | torque shares | TE loaded um | k N/(mm um) | p_max / Hertz MPa | root stress G1 / G2 MPa | elements | ccx s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for p in ok:
    sh = " / ".join(f"{q['torque_share']:.3f}" for q in p["pairs"])
    pm = " / ".join(f"{q['p_max_MPa']:.0f} ({q['hertz_p_max_MPa'] or float('nan'):.0f})" for q in p["pairs"])
    rs = " / ".join(f"{q['fillet_max_principal1_MPa'] or float('nan'):.0f}, {q['fillet_max_principal2_MPa'] or float('nan'):.0f}" for q in p["pairs"])
    print(f"| {p['index']} | {p['roll_deg']:.2f} | {len(p['pairs'])} | {sh} | {p['te_loaded_um']:.3f} | {p['mesh_stiffness_N_per_mm_um']:.2f} | {pm} | {rs} | {p['elements'][0]} | {p['seconds_ccx']:.1f} |")
PY
cat "$out/summary.md"
if [ "$docs" = 1 ]; then
  for w in te load_share contact_pressure root_stress mesh_stiffness; do
    rsvg-convert -w 780 "$out/paper/cycle_$w.svg" -o "$root/docs/cycle_$w.png"
  done
fi
