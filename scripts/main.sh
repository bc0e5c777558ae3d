#!/usr/bin/env bash
# The main job: install what is missing, build, and mesh the paper's example (§5, Table 2),
# writing its outputs to out/paper_pair/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --with-solver
./build/gearquad geometry data/paper_pair.toml -o out/paper_pair/geometry
./build/gearquad mesh data/paper_pair.toml --compare argyris -o out/paper_pair/mesh
./build/gearquad mesh data/paper_pair.toml --teeth 1 -o out/paper_pair/mesh_one_tooth
./build/gearquad mesh data/paper_pair.toml --teeth 1 --no-smooth -o out/paper_pair/mesh_one_tooth_unsmoothed
./build/gearquad mesh data/paper_pair.toml --method argyris -o out/paper_pair/mesh_argyris
./build/gearquad model data/paper_pair.toml --dialect abaqus -o out/paper_pair/model_abaqus
./build/gearquad solve data/paper_pair.toml -o out/paper_pair/solve
