#!/usr/bin/env bash
# The main job from a fresh clone: install packages, build, then run ssf on the
# embedded default. At this stage: simulate a short MAV sequence, inspect it, and
# inspect the real EuRoC excerpt when ../shared/data is beside the checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SSF_JOBS:-2}" --target ssf

out=out/main
rm -rf "$out"
mkdir -p "$out"
./build/tools/ssf simulate --profile mav --seed 1 --duration 20 --resolution 256x128 --out "$out/sim_mav"
./build/tools/ssf inspect "$out/sim_mav"
if [ -d ../shared/data/euroc/V1_01_easy_excerpt ]; then
  ./build/tools/ssf inspect ../shared/data/euroc/V1_01_easy_excerpt
fi
echo "main: outputs in $out"
