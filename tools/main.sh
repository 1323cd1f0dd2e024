#!/usr/bin/env bash
# The main job from a fresh clone: install packages, build ssf, then run the embedded
# default comparison (config/experiments/default.yaml): simulated car / MAV / hand-held
# test sequences plus KITTI 07 and EuRoC V2_02 rendered along their real motions (when
# ../shared/data is beside the checkout), clean, under each of the seven degradations
# and the `vision` / `all` presets, with the classical, learned (shipped weights in
# learned/models) and hybrid estimators side by side. Prints where the report is.
# Rendered datasets and finished runs are cached in out/compare, so a rerun is quick.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SSF_JOBS:-2}" --target ssf

# DESIGN §7: tcmalloc keeps torch's big buffers instead of faulting fresh pages each frame.
tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
./build/tools/ssf compare --out out/compare --jobs "${SSF_JOBS:-$(nproc)}"
echo "main: report in out/compare/report.html (also report.md, report.json)"
