#!/usr/bin/env bash
# Reproduces the flow-pretrained visual encoder that the shipped vision-only model
# (learned/models/vo.pt) starts from: our own "FlyingChairs" — simulator renders with
# exact dense optical flow (ssf simulate --flow) — and `ssf pretrain-flow` (FlowNetS
# decoder, multi-scale EPE). See learned/README.md for the format and the measurement.
#
# Data (128x64 gray, worlds no other training, validation or test sequence uses):
#   train: car 501-504 (30 s), handheld 601-604 (30 s), mav 701-704 (15 s) -> 3,600 pairs
#   val:   car 511 (10 s), handheld 611 (10 s), mav 711 (5 s)              ->   300 pairs
# 20 epochs, seed 1, one torch thread: 971 s wall on 2 shared cores (2026-12-13);
# best validation EPE 0.50 px (zero flow: 2.97 px).
#
# Usage: learned/pretrain_encoder.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  a build with -DSSF_WITH_TORCH=ON (default: build)
#   WORK_DIR   default out/flowpre; writes WORK_DIR/encoder.pt, reuses rendered data.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/flowpre}"
ssf="$build/tools/ssf"
data="$work/data"
mkdir -p "$data" "$work/logs"
tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

render() {  # profile seed duration
  local out="$data/$1_$2"
  [ -d "$out" ] || "$ssf" simulate --profile "$1" --seed "$2" --duration "$3" --resolution 128x64 --flow \
    --out "$out" > "$work/logs/sim_$1_$2.log" 2>&1
}
train_jobs=("car 501 30" "car 502 30" "car 503 30" "car 504 30" "handheld 601 30" "handheld 602 30"
            "handheld 603 30" "handheld 604 30" "mav 701 15" "mav 702 15" "mav 703 15" "mav 704 15")
val_jobs=("car 511 10" "handheld 611 10" "mav 711 5")
running=0
for job in "${train_jobs[@]}" "${val_jobs[@]}"; do  # two renders at a time
  render $job &
  running=$((running + 1))
  if [ "$running" -ge 2 ]; then wait -n; running=$((running - 1)); fi
done
wait
train=() val=()
for job in "${train_jobs[@]}"; do set -- $job; train+=("$data/$1_$2"); done
for job in "${val_jobs[@]}"; do set -- $job; val+=("$data/$1_$2"); done
"$ssf" pretrain-flow --config "$here/config/network/default.yaml" --data "${train[@]}" --val "${val[@]}" \
  --out "$work/encoder.pt" --epochs "${EPOCHS:-20}" --seed 1 --threads "${THREADS:-1}" 2> "$work/logs/pretrain.progress" \
  | tee "$work/logs/pretrain.log"
