#!/usr/bin/env bash
# End-to-end: the gearquad CLI on the example jobs, its outputs read back by the real readers
# where installed (gmsh for .msh, VTK's XML reader for .vtu), and bad inputs rejected cleanly.
set -u
gq=$1; data=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
fail=0
check() { if ! eval "$1"; then echo "FAILED: $2"; fail=1; else echo "ok: $2"; fi; }

for job in paper_pair asymmetric undercut unusual_profile; do
  check "'$gq' geometry '$data/$job.toml' -o '$out/$job/geo' >/dev/null" "geometry $job"
  check "[ \$(head -1 '$out/$job/geo/boundary.csv') = 'tooth,curve,t,x,y' ]" "boundary.csv header $job"
  check "grep -q '<svg' '$out/$job/geo/section.svg'" "section.svg $job"
  check "'$gq' mesh '$data/$job.toml' -o '$out/$job/mesh' >/dev/null" "mesh $job"
  for f in mesh.vtu mesh.msh mesh.svg report.json; do
    check "[ -s '$out/$job/mesh/$f' ]" "$job $f written"
  done
  check "python3 -c \"import json,sys; r=json.load(open('$out/$job/mesh/report.json')); v=r['validity']; sys.exit(0 if v['conformal'] and v['inverted']==0 and v['hanging_nodes']==0 else 1)\"" "report validity $job"
done
check "'$gq' geometry '$data/paper_pair.toml' --gear 2 --teeth 1 -o '$out/g2' >/dev/null && [ \$(wc -l < '$out/g2/points.csv') -eq 9 ]" "geometry --gear 2 --teeth 1"
check "'$gq' mesh '$data/paper_pair.toml' --nseg 4 --teeth 1 --no-refine --no-smooth -o '$out/n4' >/dev/null" "mesh --nseg --teeth --no-refine --no-smooth"
check "'$gq' --help | grep -q geometry && '$gq' mesh --help | grep -q -- --nseg" "help"

# Bad inputs: non-zero exit, a message on stderr, no output files.
bad() { # name, command
  rm -rf "$out/bad"
  if eval "$2" >/dev/null 2>"$out/err.txt"; then echo "FAILED: $1 exited 0"; fail=1; return; fi
  if ! grep -q "gearquad: error:" "$out/err.txt"; then echo "FAILED: $1 printed no error"; cat "$out/err.txt"; fail=1; return; fi
  if [ -n "$(ls -A "$out/bad" 2>/dev/null)" ]; then echo "FAILED: $1 left files"; fail=1; return; fi
  echo "ok: $1 rejected: $(head -c 160 "$out/err.txt")"
}
mkdir -p "$out/jobs"
printf '[gear1]\nmodule = 2\nteeth = 3\n' > "$out/jobs/z3.toml"
printf '[gear1]\nmodule = 2\nteeth = 30\naddendum_coef = 1.8\nprofile_shift = 1.0\n' > "$out/jobs/pointed.toml"
printf '[gear1]\nmodule = 2\nteeth = 30\nrim_inner_radius = -4\n' > "$out/jobs/rim.toml"
printf '[gear1]\nmodul = 2\n' > "$out/jobs/key.toml"
printf '[gear1]\nprofile_csv = "nothere.csv"\nteeth = 30\n' > "$out/jobs/nocsv.toml"
printf 'curve,x,y\ntop_land,0,abc\n' > "$out/jobs/bad.csv"
printf '[gear1]\nprofile_csv = "bad.csv"\nteeth = 30\n' > "$out/jobs/badcsv.toml"
bad "z below the minimum" "'$gq' geometry '$out/jobs/z3.toml' -o '$out/bad'"
bad "pointed tooth" "'$gq' mesh '$out/jobs/pointed.toml' -o '$out/bad'"
bad "negative rim radius" "'$gq' geometry '$out/jobs/rim.toml' -o '$out/bad'"
bad "unknown key" "'$gq' geometry '$out/jobs/key.toml' -o '$out/bad'"
bad "missing profile file" "'$gq' geometry '$out/jobs/nocsv.toml' -o '$out/bad'"
bad "malformed csv" "'$gq' geometry '$out/jobs/badcsv.toml' -o '$out/bad'"
bad "missing job" "'$gq' mesh '$out/jobs/none.toml' -o '$out/bad'"
bad "teeth out of range" "'$gq' mesh '$data/paper_pair.toml' --teeth 31 -o '$out/bad'"

# Real readers: gmsh for .msh (binary, the default, and --ascii), VTK for .vtu (raw binary, the
# default, zlib-compressed and ASCII), the binary files checked value for value against ASCII.
pp="$out/paper_pair/mesh"
check "'$gq' mesh '$data/paper_pair.toml' --ascii -o '$out/ascii' >/dev/null && head -c 200 '$out/ascii/mesh.vtu' | grep -q . && grep -q 'format=\"ascii\"' '$out/ascii/mesh.vtu' && sed -n 2p '$out/ascii/mesh.msh' | grep -qx '4.1 0 8'" "mesh --ascii"
check "grep -q '<AppendedData encoding=\"raw\">' '$pp/mesh.vtu' && sed -n 2p '$pp/mesh.msh' | grep -qx '4.1 1 8'" "binary outputs by default"
check "'$gq' mesh '$data/paper_pair.toml' --compress -o '$out/zlib' >/dev/null && grep -q 'vtkZLibDataCompressor' '$out/zlib/mesh.vtu' && [ \$(stat -c %s '$out/zlib/mesh.vtu') -lt \$(stat -c %s '$pp/mesh.vtu') ]" "mesh --compress"
if command -v gmsh >/dev/null 2>&1; then
  n=$(python3 -c "import json; print(json.load(open('$pp/report.json'))['mesh']['nodes'])")
  e=$(python3 -c "import json; print(json.load(open('$pp/report.json'))['mesh']['elements'])")
  for kind in binary ascii; do
    src="$pp/mesh.msh"; [ $kind = ascii ] && src="$out/ascii/mesh.msh"
    check "gmsh -nopopup -0 '$src' -o '$out/reread_$kind.msh' -format msh41 >'$out/gmsh_$kind.log' 2>&1 && grep -q 'Nodes' '$out/reread_$kind.msh' && ! grep -qi 'error' '$out/gmsh_$kind.log'" "gmsh reads the $kind mesh.msh"
    check "awk '/^\\\$Nodes/{getline; print \$2; exit}' '$out/reread_$kind.msh' | grep -qx $n" "gmsh keeps all $n nodes ($kind)"
    check "[ \$(awk '/^\\\$Elements/{f=1; getline; next} /^\\\$EndElements/{f=0} f && NF==4 && \$1==2 && \$3==3 {s+=\$4} END{print s}' '$out/reread_$kind.msh') -eq $e ]" "gmsh keeps all $e quads ($kind)"
  done
  check "cmp -s '$out/reread_binary.msh' '$out/reread_ascii.msh'" "gmsh's re-saves of the binary and the ASCII mesh.msh are identical (physical groups, entities, nodes, elements)"
  check "'$gq' quality '$out/reread_binary.msh' --json > '$out/q_gmsh.json' && python3 -c \"import json,sys; q=json.load(open('$out/q_gmsh.json')); r=json.load(open('$pp/report.json')); sys.exit(0 if q['elements']==r['mesh']['elements'] and abs(q['oddy_max']-r['quality']['oddy_max'])<1e-9*r['quality']['oddy_max'] else 1)\"" "gmsh's re-save (16 digits) of the binary mesh has our elements and f_O"
else
  echo "skip: gmsh not installed"
fi
# Debian's python3-vtk9 lives with Debian's interpreter, which may not be the first python3.
py=/usr/bin/python3; [ -x "$py" ] || py=python3
if "$py" -c "import vtk" >/dev/null 2>&1; then
  check "$py '$(dirname "$0")/read_vtu.py' '$pp/mesh.vtu' '$pp/report.json'" "VTK reads mesh.vtu"
  check "$py '$(dirname "$0")/read_vtu.py' '$pp/mesh.vtu' '$pp/report.json' '$out/ascii/mesh.vtu'" "VTK: binary mesh.vtu holds the ASCII one's values"
  check "$py '$(dirname "$0")/read_vtu.py' '$out/zlib/mesh.vtu' '$out/zlib/report.json' '$out/ascii/mesh.vtu'" "VTK: compressed mesh.vtu holds the ASCII one's values"
else
  echo "skip: python3-vtk9 not installed"
fi
# Argyris comparison mesh and the quality command on our own and on foreign files.
check "'$gq' mesh '$data/paper_pair.toml' --method argyris -o '$out/argyris' >/dev/null" "mesh --method argyris"
check "'$gq' mesh '$data/paper_pair.toml' --compare argyris -o '$out/compare' >/dev/null" "mesh --compare argyris"
check "python3 -c \"import json,sys; r=json.load(open('$out/compare/report.json')); c=r['comparison']; sys.exit(0 if c['oddy_max_ratio']>1 and r['smoothing']['sweeps']==10 else 1)\"" "report has the Argyris comparison and smoothing"
check "python3 -c \"import json,sys; r=json.load(open('$pp/report.json')); t=r['timing_s']; sys.exit(0 if 'comparison' not in r and 'argyris' not in t and all(k in t for k in ('meshing','refinement','smoothing','write_vtu','write_msh','write_svg','total')) and t['total']>=t['write_svg'] else 1)\"" "no comparison unless asked; timing_s has the writing"
for f in "$pp/mesh.msh" "$pp/mesh.vtu" "$out/argyris/mesh.msh" "$out/ascii/mesh.msh" "$out/ascii/mesh.vtu" "$out/zlib/mesh.vtu"; do
  check "'$gq' quality '$f' --json > '$out/q.json' && python3 -c \"import json,sys; q=json.load(open('$out/q.json')); sys.exit(0 if q['elements']>0 and q['inverted']==0 else 1)\"" "quality $(basename "$f")"
done
# quality: exit 3 on a mesh with an inverted element (summary still printed), an error on a
# file without quads, and --elements /dev/stdout into a redirected file: CSV then summary.
printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n6\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 2 0.5 0\n6 2 1 0\n$EndNodes\n$Elements\n3\n1 3 2 1 1 1 2 3 4\n2 3 2 1 1 2 5 6 3\n3 3 2 1 1 1 4 3 2\n$EndElements\n' > "$out/inverted.msh"
check "'$gq' quality '$out/inverted.msh' > '$out/inv.txt' 2> '$out/inv.err'; [ \$? -eq 3 ] && grep -q 'inverted: 1' '$out/inv.txt' && grep -q 'gearquad: error: .*invalid: 1 inverted' '$out/inv.err'" "quality exits 3 on an inverted element"
printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n' > "$out/tri.msh"
check "! '$gq' quality '$out/tri.msh' >/dev/null 2> '$out/tri.err' && grep -q 'no quadrilaterals to measure (1 triangles' '$out/tri.err'" "quality refuses a file without quads"
check "'$gq' quality '$out/paper_pair/mesh/mesh.vtu' --elements /dev/stdout > '$out/elements_stdout.txt' && head -1 '$out/elements_stdout.txt' | grep -q '^element,oddy' && grep -q 'Oddy f_O' '$out/elements_stdout.txt' && [ \$(grep -c '^[0-9]' '$out/elements_stdout.txt') -eq \$(python3 -c \"import json; print(json.load(open('$out/paper_pair/mesh/report.json'))['mesh']['elements'])\") ]" "quality --elements /dev/stdout into a redirected file"
if "$py" -c "import vtk" >/dev/null 2>&1; then
  check "$py '$(dirname "$0")/oddy_vs_vtk.py' '$gq' '$out/oddy'" "Oddy agrees with vtkMeshQuality on random quads"
fi
# Only what is asked: --formats; the SVG of a large mesh skipped with a note, drawn in a window.
check "'$gq' mesh '$data/paper_pair.toml' --formats vtu -o '$out/only_vtu' >/dev/null && [ \"\$(ls '$out/only_vtu' | tr '\\n' ' ')\" = 'mesh.vtu report.json ' ]" "--formats vtu writes only mesh.vtu and report.json"
check "'$gq' mesh '$data/paper_pair.toml' --nseg 24 --no-refine --no-smooth -o '$out/big' >/dev/null 2>'$out/big.err' && [ ! -e '$out/big/mesh.svg' ] && grep -q 'mesh.svg not written: 58752 elements' '$out/big.err' && [ -s '$out/big/mesh.msh' ]" "SVG of 58,752 elements skipped with a note"
check "'$gq' mesh '$data/paper_pair.toml' --nseg 24 --no-refine --no-smooth --quiet -o '$out/bigq' >/dev/null 2>'$out/bigq.err' && [ ! -s '$out/bigq.err' ]" "--quiet: nothing on stderr"
check "'$gq' mesh '$data/paper_pair.toml' --nseg 24 --no-refine --no-smooth --window -1,31,1,33 -o '$out/window' >/dev/null && n=\$(grep -c '<polygon' '$out/window/mesh.svg') && [ \$n -gt 100 ] && [ \$n -lt 50000 ]" "--window draws a part of a large mesh"
bad "unknown format" "'$gq' mesh '$data/paper_pair.toml' --formats vtu,stl -o '$out/bad'"
bad "bad window" "'$gq' mesh '$data/paper_pair.toml' --window 1,2,3 -o '$out/bad'"
bad "empty window" "'$gq' mesh '$data/paper_pair.toml' --window 1,2,0,3 -o '$out/bad'"
bad "unknown comparison" "'$gq' mesh '$data/paper_pair.toml' --compare gmsh -o '$out/bad'"
# A failure while writing (file size limit) leaves the earlier outputs as they were and no temporary files.
cp -r "$pp" "$out/keep"
if (trap '' XFSZ; ulimit -f 200; "$gq" mesh "$data/paper_pair.toml" --nseg 16 --no-refine --no-smooth -o "$out/keep" >/dev/null 2>"$out/err.txt"); then
  echo "FAILED: a write beyond the file size limit exited 0"; fail=1
elif ! grep -q "failed writing" "$out/err.txt" || ! cmp -s "$pp/mesh.vtu" "$out/keep/mesh.vtu" || ! cmp -s "$pp/report.json" "$out/keep/report.json" || ls "$out/keep" | grep -q tmp; then
  echo "FAILED: a failed write replaced outputs or left temporary files: $(cat "$out/err.txt") $(ls "$out/keep")"; fail=1
else echo "ok: a failed write keeps the old outputs and removes its temporary files: $(head -c 120 "$out/err.txt")"; fi

# Sweep: every combination valid or a clear error, one CSV row each, a summary line.
check "'$gq' sweep '$data/asymmetric.toml' --vary pressure_angle_right=14.5:35:5 --vary teeth=10:150:35 --vary nseg=1:3:2 -o '$out/sweep.csv' > '$out/sweep.txt' && [ \$(wc -l < '$out/sweep.csv') -eq 51 ] && grep -q '^sweep: 50 combinations' '$out/sweep.txt' && ! grep -q ',invalid,' '$out/sweep.csv'" "sweep over 50 asymmetric gears"
bad "sweep with a bad range" "'$gq' sweep '$data/asymmetric.toml' --vary teeth=10:5:1 -o '$out/bad/s.csv'"

# The FE model: both dialects written; no pair, no model and no files; a failing ccx leaves no results.
check "'$gq' model '$data/paper_pair.toml' --dialect abaqus -o '$out/abaqus' >/dev/null && grep -q '^\*RIGID BODY' '$out/abaqus/model.inp'" "model --dialect abaqus"
check "'$gq' model '$data/paper_pair.toml' -o '$out/calculix' >/dev/null && grep -q '^\*EQUATION' '$out/calculix/model.inp'" "model (CalculiX dialect)"
bad "model without a pair" "'$gq' model '$data/undercut.toml' -o '$out/bad'"
mkdir -p "$out/fakebin"; printf '#!/bin/sh\necho "*ERROR in something"\nexit 1\n' > "$out/fakebin/ccx"; chmod +x "$out/fakebin/ccx"
if PATH="$out/fakebin:$PATH" "$gq" solve "$data/paper_pair.toml" -o "$out/failsolve" >/dev/null 2>"$out/err.txt"; then
  echo "FAILED: solve with a failing ccx exited 0"; fail=1
elif [ -e "$out/failsolve/results.json" ] || ! grep -q "CalculiX failed" "$out/err.txt"; then
  echo "FAILED: solve with a failing ccx left results or no message"; fail=1
else echo "ok: a failing ccx gives an error and no results.json"; fi
# solve --verify with ccx chosen by path: progress on stderr, the finer solve in verify/, each
# figure's change in results.json (about 30 s: two solves of the paper's pair).
if ccx_path=$(command -v ccx); then
  check "'$gq' solve '$data/paper_pair.toml' -o '$out/verify' --verify --ccx '$ccx_path' --threads 1 >/dev/null 2>'$out/verify.err' && grep -q 'ccx increment 1 (attempt 1)' '$out/verify.err' && grep -q 'verify: contact 0/0 p_max_MPa' '$out/verify.err' && [ -e '$out/verify/verify/results.json' ] && python3 -c \"import json,sys; r=json.load(open('$out/verify/results.json')); v=r['verify']; c={x['figure']: x for x in v['changes']}; f=r['force_balance']; sys.exit(0 if abs(c['contact 0/0 p_max_MPa']['change'])<0.01 and c['contact 0/0 p_max_MPa']['finer']>0 and f['ok'] and abs(f['relative_error'])<0.005 and r['solver']['program']=='$ccx_path' else 1)\"" "solve --verify --ccx PATH: progress, finer solve, changes, force balance"
else echo "skip: ccx not installed (solve --verify)"; fi

# Command-line conventions: usage errors exit 1 with CLI11's message; --version; the version in the JSON.
for args in "mesh" "mesh '$data/paper_pair.toml' --nseg 0 -o '$out/u'" "mesh '$data/paper_pair.toml' --bogus -o '$out/u'" \
            "mesh '$data/paper_pair.toml' --teeth -1 -o '$out/u'" "frobnicate"; do
  eval "'$gq' $args" >/dev/null 2>"$out/err.txt"; rc=$?
  if [ $rc -ne 1 ] || [ ! -s "$out/err.txt" ] || grep -q '[0-9]\{40\}' "$out/err.txt"; then
    echo "FAILED: usage error 'gearquad $args' exited $rc or printed no short message"; fail=1
  else echo "ok: usage error exits 1: gearquad $args"; fi
done
check "'$gq' --version | grep -q '^gearquad [0-9]*\.[0-9]*\.[0-9]*$'" "--version"
check "python3 -c \"import json,sys; r=json.load(open('$pp/report.json')); sys.exit(0 if r['gearquad_version'] else 1)\"" "version in report.json"
exit $fail
