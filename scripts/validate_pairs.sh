#!/usr/bin/env bash
# Validation of the pair solve on a spread of pairs (long: CalculiX, not part of the CI run). For
# each job: `gearquad solve --verify` (the default automatic contact refinement, then one more
# level at every contact and fillet area), and per contact: FE p_max against Hertz at the FE
# force share, the change one level finer, the force balance (CalculiX's contact forces against
# the torque) and the torque balance at O2; per loaded fillet the FE maximum principal stress
# beside ISO 6336-3 method B. Writes out/validate_pairs/<name>/ and out/validate_pairs/table.md.
# Usage: scripts/validate_pairs.sh [job.toml ...]   (default: the paper's pair without its
# [model] contact override, the paper's pair as it is, and data/pairs/*.toml but
# high_contact_ratio, which is long; give it by name to include it). SKIP_VERIFY="name ..." solves
# those jobs without --verify (a convergence run too large for the machine); THREADS=N for ccx.
set -uo pipefail
cd "$(dirname "$0")/.."
gq=./build/gearquad
out=out/validate_pairs
mkdir -p "$out/jobs"
# The paper's pair with the automatic contact refinement instead of its contact_level/radius.
grep -v '^contact_radius\|^contact_level' data/paper_pair.toml > "$out/jobs/paper_pair_auto.toml"
jobs=("$@")
if [ ${#jobs[@]} -eq 0 ]; then
  jobs=("$out/jobs/paper_pair_auto.toml" data/paper_pair.toml)
  for j in data/pairs/*.toml; do [ "$(basename "$j")" = high_contact_ratio.toml ] || jobs+=("$j"); done
fi
for job in "${jobs[@]}"; do
  name=$(basename "$job" .toml)
  echo "== $name"
  rm -rf "${out:?}/$name"
  verify=--verify
  case " ${SKIP_VERIFY:-} " in *" $name "*) verify= ;; esac
  "$gq" solve "$job" -o "$out/$name" $verify --threads "${THREADS:-1}" --quiet > "$out/$name.log" 2>&1 || echo "   (did not solve: $(tail -1 "$out/$name.log"))"
done
python3 - "$out" "${jobs[@]}" <<'PY'
import json, os, sys
out, jobs = sys.argv[1], sys.argv[2:]
def load(p): return json.load(open(p)) if os.path.exists(p) else None
lines = ["| pair | elements G1 / G2 | contact (teeth) | share | elements across width | FE p_max (MPa) | Hertz at FE force (MPa) | difference | one level finer | force balance | torque balance | loaded fillet FE σ1 / ISO σF0 (MPa) | largest change one level finer |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for job in jobs:
    name = os.path.basename(job)[:-5]
    d = load(f"{out}/{name}/results.json")
    if d is None:
        lines.append(f"| {name} | did not solve | | | | | | | | | | | |"); continue
    v = d.get("verify", {})
    ch = {c["figure"]: c["change"] for c in v.get("changes", [])}
    fb, tb = d["force_balance"], d["torque_balance"]
    iso = {r["gear"]: r for r in d["root_stress_iso6336"] if "sigma_F0_MPa" in r}
    fil = [f for f in d["fillet_stress"] if f["gear"] == 1 and f["fillet"].startswith("right") and f["tooth"] == iso.get(1, {}).get("tooth")]
    root = "%.0f / %.0f (%+.1f %%)" % (fil[0]["max_principal_MPa"], iso[1]["sigma_F0_MPa"], 100 * (fil[0]["max_principal_MPa"] / iso[1]["sigma_F0_MPa"] - 1)) if fil and 1 in iso else "n/a"
    for i, c in enumerate(d["contacts"]):
        first = i == 0
        hp = c["hertz_at_fe_force"].get("p_max_MPa")
        key = "contact %d/%d p_max_MPa" % (c["tooth1"], c["tooth2"])
        change = "%+.2f %%" % (100 * ch[key]) if key in ch else "–"
        diff = "%+.1f %%" % (100 * (c["p_max_MPa"] / hp - 1)) if hp else "n/a"
        across = c["elements_across_width"] or 0
        cells = [name if first else "",
                 "%d / %d" % (d["model"]["G1"]["elements"], d["model"]["G2"]["elements"]) if first else "",
                 "%d/%d%s" % (c["tooth1"], c["tooth2"], " (primary)" if c["primary"] else ""),
                 "%.0f %%" % (100 * c["share"]), "%.1f" % across, "%.0f" % c["p_max_MPa"],
                 "%.0f" % hp if hp else "n/a", diff, change,
                 "%+.2f %%" % (100 * fb["relative_error"]) if first else "",
                 "%.2f %%" % (100 * tb["relative_error"]) if first else "",
                 root if first else "",
                 "%.2f %%" % (100 * v["largest_change"]) if first and v else ""]
        lines.append("| " + " | ".join(cells) + " |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
