#!/usr/bin/env bash
# gearquad model --driving-flanks (issue 12): the reversed deck of the asymmetric pair is the
# deck of the pair with its flanks swapped by hand, report.json states the sense and the frame,
# a bad value is a usage error naming the option, the job key works as the option does, and
# `gearquad mesh` of a left-driving job meshes the same mirror image.
#   cli_sense.sh GEARQUAD DATA_DIR OUT_DIR
set -u
gq=$1 data=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
"$gq" model "$data/pairs/asymmetric_35_20.toml" -o "$out/left" --driving-flanks left -q || fail "model --driving-flanks left"
"$gq" model "$data/pairs/asymmetric_20_35.toml" -o "$out/hand" -q || fail "model of the hand-swapped job"
"$gq" model "$data/pairs/asymmetric_35_20.toml" -o "$out/right" -q || fail "model, default sense"
cmp -s "$out/left/model.inp" "$out/hand/model.inp" || fail "the reversed deck is not the hand-swapped job's deck"
for m in mesh_gear1.vtu mesh_gear2.vtu; do cmp -s "$out/left/$m" "$out/hand/$m" || fail "$m differs from the hand-swapped job's"; done
cmp -s "$out/left/model.inp" "$out/right/model.inp" && fail "the reversed deck is the forward deck"
python3 - "$out" <<'PY' || fail "report.json's loading"
import json, sys
d = sys.argv[1]
l = json.load(open(d + "/left/report.json"))
r = json.load(open(d + "/right/report.json"))
assert l["loading"]["driving_flanks"] == "left" and l["loading"]["frame"] == "mirrored", l["loading"]
assert l["loading"]["gear1_turns"] == "counter-clockwise"
assert l["loading"]["loaded_flank_pressure_angle_deg"] == [35.0, 35.0], l["loading"]
assert abs(l["loading"]["operating_pressure_angle_deg"] - 35.0) < 1e-9
assert l["model"]["pair"]["drive"]["flanks"] == "left" and l["model"]["pair"]["coast"]["flanks"] == "right"
assert r["loading"]["driving_flanks"] == "right" and r["loading"]["frame"] == "job"
assert r["loading"]["loaded_flank_pressure_angle_deg"] == [20.0, 20.0]
assert r["model"]["pair"]["drive"]["flanks"] == "right"
# The drive side of the reversed model is the coast side of the forward one.
assert abs(l["model"]["pair"]["drive"]["contact_ratio"] - r["model"]["pair"]["coast"]["contact_ratio"]) < 1e-9
PY
msg=$("$gq" model "$data/pairs/asymmetric_35_20.toml" -o "$out/bad" --driving-flanks up 2>&1) && fail "--driving-flanks up accepted"
[[ $msg == *--driving-flanks* ]] || fail "the usage error does not name --driving-flanks: $msg"
sed 's/^torque = 300.0$/torque = 300.0\ndriving_flanks = "left"/' "$data/pairs/asymmetric_35_20.toml" > "$out/left_key.toml"
grep -q '^driving_flanks = "left"' "$out/left_key.toml" || fail "could not write the job with the key"
"$gq" model "$out/left_key.toml" -o "$out/key" -q || fail "model of the job with driving_flanks = left"
cmp -s "$out/key/model.inp" "$out/hand/model.inp" || fail "[pair] driving_flanks = left is not --driving-flanks left"
# `gearquad mesh` of the left-driving job meshes the same mirror image (contact areas at its
# right-flank contact), says so, and is not the forward job's mesh.
for g in 1 2; do
  "$gq" mesh "$out/left_key.toml" -o "$out/mesh_left$g" --gear $g -q || fail "mesh --gear $g of the job with driving_flanks = left"
  "$gq" mesh "$data/pairs/asymmetric_20_35.toml" -o "$out/mesh_hand$g" --gear $g -q || fail "mesh --gear $g of the hand-swapped job"
  cmp -s "$out/mesh_left$g/mesh.vtu" "$out/mesh_hand$g/mesh.vtu" || fail "mesh --gear $g of the left-driving job is not the hand-swapped job's"
  grep -q '"frame": "mirrored' "$out/mesh_left$g/report.json" || fail "mesh report.json does not state the mirrored frame"
done
"$gq" mesh "$data/pairs/asymmetric_35_20.toml" -o "$out/mesh_right" -q || fail "mesh, default sense"
cmp -s "$out/mesh_left1/mesh.vtu" "$out/mesh_right/mesh.vtu" && fail "the left-driving mesh is the forward mesh"
msg=$("$gq" mesh "$out/left_key.toml" -o "$out/mesh_msg" 2>&1 >/dev/null) || fail "mesh of the left-driving job (not quiet)"
[[ $msg == *mirror* ]] || fail "gearquad mesh does not say the left-driving job is meshed as its mirror image: $msg"
sed 's/^torque = 300.0$/torque = 300.0\ndriving_flanks = "both"/' "$data/pairs/asymmetric_35_20.toml" > "$out/bad_key.toml"
msg=$("$gq" model "$out/bad_key.toml" -o "$out/bad" -q 2>&1) && fail "driving_flanks = both accepted"
[[ $msg == *"pair.driving_flanks"* ]] || fail "the job error does not name pair.driving_flanks: $msg"
echo "cli_sense: ok"
