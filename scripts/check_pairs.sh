#!/usr/bin/env bash
# Meshes both gears of every validation pair job (data/pairs/*.toml, and the paper's pair) with
# the gearquad CLI and prints one line per gear: elements, validity, f_O max / avg, minimum
# scaled Jacobian. Usage: scripts/check_pairs.sh [path/to/gearquad] [out dir]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
gq="${1:-$here/build/gearquad}"
out="${2:-$here/out/check_pairs}"
mkdir -p "$out"
status=0
for job in "$here/data/paper_pair.toml" "$here"/data/pairs/*.toml; do
  name="$(basename "$job" .toml)"
  for g in 1 2; do
    dir="$out/$name/gear$g"
    if "$gq" mesh "$job" --gear "$g" -o "$dir" > "$dir.log" 2>&1; then
      python3 - "$dir/report.json" "$name" "$g" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); q = r["quality"]; v = r["validity"]
print(f"{sys.argv[2]:26s} gear {sys.argv[3]}: {r['mesh']['elements']:6d} elements, "
      f"conformal {v['conformal']}, inverted {v['inverted']}, hanging {v['hanging_nodes']}, "
      f"f_O max {q['oddy_max']:.2f} avg {q['oddy_avg']:.3f}, scaled Jacobian min {q['scaled_jacobian_min']:.3f}")
PY
    else
      echo "$name gear $g: FAILED: $(tail -1 "$dir.log")"
      status=1
    fi
  done
done
exit $status
