#!/usr/bin/env bash
# Contact resolution on validation pairs (long: CalculiX, not part of the CI run). For each job:
# the default solve (automatic contact refinement, [model] contact_elements = 12 unless the job
# overrides it), then the same job with one more level at the contacts ([model] contact_level =
# the largest automatic level + 1, radius automatic): FE p_max against Hertz at the FE force
# share, the change with the finer level, the force balance (integrated pressure) and the torque
# balance at O2. Writes out/validate_pairs/<name>/{default,finer}/ and out/validate_pairs/table.md.
# Usage: scripts/validate_pairs.sh [job.toml ...]   (default: the paper's pair without its
# [model] contact override, the paper's pair as it is, testrig_shifted, undercut_pinion,
# high_contact_ratio)
set -uo pipefail
cd "$(dirname "$0")/.."
gq=./build/gearquad
out=out/validate_pairs
mkdir -p "$out/jobs"
# The paper's pair with the automatic contact refinement instead of its contact_level/radius.
grep -v '^contact_radius\|^contact_level' data/paper_pair.toml > "$out/jobs/paper_pair_auto.toml"
jobs=("$@")
[ ${#jobs[@]} -eq 0 ] && jobs=("$out/jobs/paper_pair_auto.toml" data/paper_pair.toml data/pairs/testrig_shifted.toml
                               data/pairs/undercut_pinion.toml data/pairs/high_contact_ratio.toml)
for job in "${jobs[@]}"; do
  name=$(basename "$job" .toml)
  echo "== $name"
  rm -rf "${out:?}/$name"
  if ! "$gq" solve "$job" -o "$out/$name/default" --quiet; then echo "   (default did not solve)"; continue; fi
  # One more level: the largest automatic level + 1 at every contact, on both gears.
  python3 - "$job" "$out/$name/default/results.json" "$out/jobs/${name}_finer.toml" <<'PY'
import json, os, re, sys
job, res, dst = sys.argv[1:]
r = json.load(open(res))
cr = r["model"]["contact_refinement"]
levels = [a["level"] for g in ("G1", "G2") for a in cr[g]]
lvl = max(levels) + 1 if levels else 1
s = open(job).read()
s = re.sub(r"(?m)^contact_(level|radius)\s*=.*\n", "", s)
s = re.sub(r'(?m)^profile_csv\s*=\s*"([^"/][^"]*)"', lambda m: 'profile_csv = "%s"' % os.path.abspath(os.path.join(os.path.dirname(job), m.group(1))), s)
if "[model]" not in s: s += "\n[model]\n"
s = s.replace("[model]", "[model]\ncontact_level = %d" % lvl, 1)
open(dst, "w").write(s)
PY
  if ! "$gq" solve "$out/jobs/${name}_finer.toml" -o "$out/$name/finer" --quiet; then echo "   (finer did not solve)"; fi
done
python3 - "$out" "${jobs[@]}" <<'PY'
import json, os, sys
out, jobs = sys.argv[1], sys.argv[2:]
def load(p): return json.load(open(p)) if os.path.exists(p) else None
lines = ["| pair | elements per gear (G1 / G2) | contact levels G1 / G2 | contact (teeth) | share | elements across width | FE p_max (MPa) | Hertz at FE force (MPa) | difference | one level finer: p_max change | force balance | torque balance |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
for job in jobs:
    name = os.path.basename(job)[:-5]
    d, f = load(f"{out}/{name}/default/results.json"), load(f"{out}/{name}/finer/results.json")
    if d is None:
        lines.append(f"| {name} | did not solve | | | | | | | | | | |"); continue
    cr = d["model"]["contact_refinement"]
    lv = " / ".join(",".join(str(a["level"]) for a in cr[g]) or "job" for g in ("G1", "G2"))
    fb, tb = d["force_balance"], d["torque_balance"]
    for i, c in enumerate(d["contacts"]):
        first = i == 0
        hp = c["hertz_at_fe_force"].get("p_max_MPa")
        fc = f["contacts"][i] if f and i < len(f["contacts"]) else None
        change = "%+.1f %%" % (100 * (fc["p_max_MPa"] / c["p_max_MPa"] - 1)) if fc and c["p_max_MPa"] > 0 else "–"
        diff = "%+.1f %%" % (100 * (c["p_max_MPa"] / hp - 1)) if hp else "–"
        across = c["elements_across_width"] or 0
        cells = [name if first else "",
                 "%d / %d" % (d["model"]["G1"]["elements"], d["model"]["G2"]["elements"]) if first else "",
                 lv if first else "",
                 "%d/%d%s" % (c["tooth1"], c["tooth2"], " (primary)" if c["primary"] else ""),
                 "%.0f %%" % (100 * c["share"]), "%.1f" % across, "%.0f" % c["p_max_MPa"],
                 "%.0f" % hp if hp else "n/a", diff, change,
                 "%+.1f %%" % (100 * fb["relative_error"]) if first else "",
                 "%.2f %%" % (100 * tb["relative_error"]) if first else ""]
        lines.append("| " + " | ".join(cells) + " |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
