#!/usr/bin/env bash
# Installs the Debian packages gearquad needs (only those missing), then configures and builds
# it in ./build (Release, Ninja, ccache). Usage: scripts/setup.sh [--with-solver|--with-test-tools]
#   --with-solver      also installs CalculiX (calculix-ccx) for `gearquad solve`
#   --with-test-tools  also installs what the tests read and run: gmsh, python3-vtk9, calculix-ccx
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(g++ cmake ninja-build ccache pkg-config libcgal-dev libeigen3-dev libboost-dev libgmp-dev libmpfr-dev
      catch2 libcli11-dev libtoml11-dev nlohmann-json3-dev libbenchmark-dev python3 librsvg2-bin zlib1g-dev time)
case "${1:-}" in
  --with-test-tools) pkgs+=(gmsh python3-vtk9 calculix-ccx) ;;
  --with-solver) pkgs+=(calculix-ccx) ;;
esac
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build
