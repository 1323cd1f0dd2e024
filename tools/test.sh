#!/usr/bin/env bash
# The test suite from a fresh clone: install packages, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SSF_JOBS:-2}"
ctest --test-dir build --output-on-failure -j"${SSF_JOBS:-2}" --timeout 900
