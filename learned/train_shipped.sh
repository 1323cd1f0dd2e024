#!/usr/bin/env bash
# Reproduces the shipped weights learned/models/{vo,direct,soft,hard}.pt.
#
# Data recipe (simulated, ssf simulate at 128x64 = the default network input, so no
# resize; worlds differ by seed, so training, validation and the main job's test
# sequences (seeds 1..99) never share a world):
#   train: car seeds 101-102 (60 s, 10 Hz), handheld 201-202 (60 s, 10 Hz),
#          mav 301-303 (30 s, 20 Hz)             -> about 4,200 frame pairs
#   val:   car 111 (20 s), handheld 211 (20 s), mav 311 (10 s) -> about 600 pairs
# One model per variant, shared by the three profiles (the IMU window is resampled
# to a fixed count and carries its length, so 10 Hz / 100 Hz and 20 Hz / 200 Hz fit).
# Network and training settings: config/network/default.yaml; seeds fixed (--seed 1).
#
# Usage: learned/train_shipped.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  a build with -DSSF_WITH_TORCH=ON (default: build)
#   WORK_DIR   data and logs (default: out/learned); existing data folders are reused.
# Env: EPOCHS (default from the config), THREADS (torch threads; 1 on a busy machine,
#      where OpenMP barriers stall), VARIANTS (default "vo direct soft hard"),
#      LOG_DIR (default WORK_DIR/logs).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
ssf="$build/tools/ssf"
data="$work/data"
models="$here/learned/models"
logs="${LOG_DIR:-$work/logs}"
mkdir -p "$data" "$logs" "$models"

tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
# DESIGN §7: glibc returns big tensors to the OS every step; tcmalloc keeps them.
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"  # no spinning on a shared machine

simulate() {  # profile seed duration: renders data/<profile>_<seed> unless it exists
  local out="$data/$1_$2"
  if [ ! -d "$out" ]; then
    "$ssf" simulate --profile "$1" --seed "$2" --duration "$3" --resolution 128x64 --out "$out" \
      > "$logs/sim_$1_$2.log" 2>&1
  fi
}
train_jobs=("car 101 60" "car 102 60" "handheld 201 60" "handheld 202 60" "mav 301 30" "mav 302 30" "mav 303 30")
val_jobs=("car 111 20" "handheld 211 20" "mav 311 10")
# Two renders at a time (the machine has two cores).
running=0
for job in "${val_jobs[@]}" "${train_jobs[@]}"; do
  simulate $job &
  running=$((running + 1))
  if [ "$running" -ge 2 ]; then wait -n; running=$((running - 1)); fi
done
wait
train=() val=()
for job in "${train_jobs[@]}"; do set -- $job; train+=("$data/$1_$2"); done
for job in "${val_jobs[@]}"; do set -- $job; val+=("$data/$1_$2"); done
for d in "${train[@]}" "${val[@]}"; do [ -d "$d" ] || { echo "missing $d" >&2; exit 1; }; done
[ "${DATA_ONLY:-0}" = 1 ] && exit 0

epochs_arg=()
[ -n "${EPOCHS:-}" ] && epochs_arg=(--epochs "$EPOCHS")
[ -n "${THREADS:-}" ] && epochs_arg+=(--threads "$THREADS")
for variant in ${VARIANTS:-vo direct soft hard}; do
  start=$(date +%s)
  resume=()
  # RESUME=1 continues from the last epoch checkpoint (seeds derive from (seed, epoch)
  # and the optimizer state is saved, so this matches an uninterrupted run).
  [ "${RESUME:-0}" = 1 ] && [ -e "$work/$variant.pt.ckpt" ] && resume=(--resume "$work/$variant.pt.ckpt")
  "$ssf" train --config "$here/config/network/default.yaml" --variant "$variant" --seed 1 "${epochs_arg[@]}" "${resume[@]}" \
    --data "${train[@]}" --val "${val[@]}" --out "$work/$variant.pt" 2>"$logs/train_$variant.progress" \
    | tee -a "$logs/train_$variant.log"
  echo "$variant: $(( $(date +%s) - start )) s" | tee -a "$logs/times.txt"
  cp "$work/$variant.pt" "$models/$variant.pt"
done
du -ch "$models"/*.pt | tail -1
