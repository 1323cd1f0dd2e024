#!/usr/bin/env bash
# The main job from a fresh clone: install packages, build, then run ssf on the
# embedded default. At this stage: simulate a short MAV sequence, inspect it, run
# the MSCKF on it (started from ground truth, flagged as benchmarking) clean and
# under the `all` degradations, evaluate both with a report, and inspect the real
# EuRoC excerpt when ../shared/data is beside the checkout.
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
gt="$out/sim_mav/mav0/state_groundtruth_estimate0/data.csv"
for condition in none all; do
  ./build/tools/ssf run -e msckf "$out/sim_mav" --init ground-truth --degrade "$condition" --seed 3 \
      --out "$out/msckf_$condition.tum" --diagnostics "$out/msckf_${condition}_diagnostics.json"
  ./build/tools/ssf evaluate --gt "$gt" --gt-format euroc --est "$out/msckf_$condition.tum" --est-format tum \
      --align posyaw --name "msckf ($condition)" --json "$out/msckf_$condition.json" --report "$out/report_$condition"
done
if [ -d ../shared/data/euroc/V1_01_easy_excerpt ]; then
  ./build/tools/ssf inspect ../shared/data/euroc/V1_01_easy_excerpt
fi
echo "main: outputs in $out (reports: $out/report_none/report.html, $out/report_all/report.html)"
