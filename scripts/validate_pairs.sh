#!/usr/bin/env bash
# Validation of the pair solve on a spread of pairs (long: CalculiX, not part of the CI run). For
# each job: `gearquad solve --verify` (the default automatic contact refinement, then one more
# level at every contact and fillet area), and per contact: FE p_max against Hertz at the FE
# force share, the change one level finer, the force balance (CalculiX's contact forces against
# the torque) and the torque balance at O2; per loaded fillet the FE maximum principal stress
# beside ISO 6336-3 method B and its change one level finer, and how far the FE contact reaches
# against the automatic circle's radius (pressure > 0 nodes from the contact point). Writes out/validate_pairs/<name>/ and out/validate_pairs/table.md.
# Usage: scripts/validate_pairs.sh [job.toml ...]   (default: the paper's pair without its
# [model] contact override, the paper's pair as it is, the tip relief pair without its override
# (at the pitch point and near the relief start),
# and data/pairs/*.toml but
# high_contact_ratio, which is long; give it by name to include it). SKIP_VERIFY="name ..." solves
# those jobs without --verify (a convergence run too large for the machine); THREADS=N for ccx;
# TABLE_ONLY=1 writes the table from the outputs there without solving.
set -uo pipefail
cd "$(dirname "$0")/.."
gq=./build/gearquad
out=out/validate_pairs
mkdir -p "$out/jobs"
# The paper's pair with the automatic contact refinement instead of its contact_level/radius.
grep -v '^contact_radius\|^contact_level' data/paper_pair.toml > "$out/jobs/paper_pair_auto.toml"
# The tip relief pair likewise (its job keeps the paper's circle at Q); its profile CSV beside it.
sed 's|^profile_csv = "tip_relief.csv"|profile_csv = "../../../data/pairs/tip_relief.csv"|' data/pairs/tip_relief.toml |
  grep -v '^contact_radius\|^contact_level' > "$out/jobs/tip_relief_auto.toml"
# And with its contact near the relief start: gear 1 turned 2.0 deg past the pitch point (the
# job's pitch point is at 3.0 deg), 0.08 deg of roll before the highest point of single contact
# where the relief begins, so that the contact straddles the relief's kink: Hertz applies least.
sed 's|^contact = "pitch_point"|rotation = 1.0|' "$out/jobs/tip_relief_auto.toml" > "$out/jobs/tip_relief_start.toml"
jobs=("$@")
if [ ${#jobs[@]} -eq 0 ]; then
  jobs=("$out/jobs/paper_pair_auto.toml" data/paper_pair.toml "$out/jobs/tip_relief_auto.toml" "$out/jobs/tip_relief_start.toml")
  for j in data/pairs/*.toml; do [ "$(basename "$j")" = high_contact_ratio.toml ] || jobs+=("$j"); done
fi
for job in "${jobs[@]}"; do
  [ -n "${TABLE_ONLY:-}" ] && break
  name=$(basename "$job" .toml)
  echo "== $name"
  rm -rf "${out:?}/$name"
  verify=--verify
  case " ${SKIP_VERIFY:-} " in *" $name "*) verify= ;; esac
  "$gq" solve "$job" -o "$out/$name" $verify --threads "${THREADS:-1}" --quiet > "$out/$name.log" 2>&1 || echo "   (did not solve: $(tail -1 "$out/$name.log"))"
done
python3 - "$out" "${jobs[@]}" <<'PY'
import csv, json, math, os, sys
out, jobs = sys.argv[1], sys.argv[2:]
def load(p): return json.load(open(p)) if os.path.exists(p) else None
def extent(dirname, d):
    # Per contact: the farthest slave node with pressure > 0 (nodes go to the nearest contact
    # point) from the contact analysis' point, against the automatic circle's radius there.
    p = f"{dirname}/pressure.csv"
    areas = {a["name"]: a["radius_mm"] for a in d["model"].get("contact_refinement", {}).get("G1", [])}
    if not os.path.exists(p) or not areas: return {}
    pts = [(c["tooth1"], c["tooth2"], c["world"]) for c in d["contacts"]]
    far = {}
    for row in csv.DictReader(open(p)):
        if float(row["pressure_MPa"]) <= 0: continue
        x, y = float(row["x"]), float(row["y"])
        dist, key = min((math.hypot(x - w[0], y - w[1]), (t1, t2)) for t1, t2, w in pts)
        far[key] = max(far.get(key, 0.0), dist)
    return {k: v / areas["model_contact_t%d_%d" % k] for k, v in far.items() if "model_contact_t%d_%d" % k in areas}
lines = ["| pair | elements G1 / G2 | contact (teeth) | share | elements across width | contact extent / circle radius | FE p_max (MPa) | Hertz at FE force (MPa) | difference | one level finer | force balance | torque balance | loaded fillet FE σ1 / ISO σF0 (MPa) | loaded fillet σ1 one level finer | largest change one level finer (figure) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for job in jobs:
    name = os.path.basename(job)[:-5]
    d = load(f"{out}/{name}/results.json")
    if d is None:
        lines.append(f"| {name} | did not solve |" + " |" * 13); continue
    v = d.get("verify", {})
    ch = {c["figure"]: c["change"] for c in v.get("changes", [])}
    fb, tb = d["force_balance"], d["torque_balance"]
    ext = extent(f"{out}/{name}", d)
    iso = {r["gear"]: r for r in d["root_stress_iso6336"] if "sigma_F0_MPa" in r}
    fil = [f for f in d["fillet_stress"] if f["gear"] == 1 and f["fillet"].startswith("right") and f["tooth"] == iso.get(1, {}).get("tooth")]
    root = "%.0f / %.0f (%+.1f %%)" % (fil[0]["max_principal_MPa"], iso[1]["sigma_F0_MPa"], 100 * (fil[0]["max_principal_MPa"] / iso[1]["sigma_F0_MPa"] - 1)) if fil and 1 in iso else "n/a"
    tooth = iso.get(1, {}).get("tooth", d["contacts"][0]["tooth1"] if d["contacts"] else 0)
    sk = "fillet G1 tooth %d right max_principal_MPa" % tooth
    sig = "%+.2f %%" % (100 * ch[sk]) if sk in ch else "–"
    worst = max(ch.items(), key=lambda kv: abs(kv[1]))[0] if ch else ""
    for i, c in enumerate(d["contacts"]):
        first = i == 0
        hp = c["hertz_at_fe_force"].get("p_max_MPa")
        key = "contact %d/%d p_max_MPa" % (c["tooth1"], c["tooth2"])
        change = "%+.2f %%" % (100 * ch[key]) if key in ch else "–"
        diff = "%+.1f %%" % (100 * (c["p_max_MPa"] / hp - 1)) if hp else "n/a"
        across = c["elements_across_width"] or 0
        e = ext.get((c["tooth1"], c["tooth2"]))
        cells = [name if first else "",
                 "%d / %d" % (d["model"]["G1"]["elements"], d["model"]["G2"]["elements"]) if first else "",
                 "%d/%d%s" % (c["tooth1"], c["tooth2"], " (primary)" if c["primary"] else ""),
                 "%.0f %%" % (100 * c["share"]), "%.1f" % across, "%.2f" % e if e is not None else "–",
                 "%.0f" % c["p_max_MPa"], "%.0f" % hp if hp else "n/a", diff, change,
                 "%+.2f %%" % (100 * fb["relative_error"]) if first else "",
                 "%.2f %%" % (100 * tb["relative_error"]) if first else "",
                 root if first else "", sig if first else "",
                 "%.2f %% (%s)" % (100 * v["largest_change"], worst) if first and v else ""]
        lines.append("| " + " | ".join(cells) + " |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
