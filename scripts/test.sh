#!/usr/bin/env bash
# The whole test suite: install what is missing (with the real readers), build, run ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --with-test-tools
cd build
ctest --output-on-failure -j2 --timeout 1200 --no-tests=error
