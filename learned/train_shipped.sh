#!/usr/bin/env bash
# Reproduces the shipped weights learned/models/{vo,direct,soft,hard}.pt.
#
# Data recipe: pure simulation PLUS images rendered along the REAL motions of the train
# splits (config/splits/{kitti,euroc}.yaml), all at 128x64 = the default network input
# (no resize; intrinsics scaled by ssf simulate --resolution). Worlds differ by seed, so
# training, validation and the main job's test sequences (seeds 1..99) never share a world.
#   simulated (ssf simulate --profile):
#     train: car seeds 101-102 (60 s, 10 Hz), handheld 201-202 (60 s, 10 Hz),
#            mav 301-303 (30 s, 20 Hz)                        -> about 4,200 frame pairs
#     val:   car 111 (20 s), handheld 211 (20 s), mav 311 (10 s) -> about 600 pairs
#   real motion (ssf simulate --trajectory; the held-out test drives/flights KITTI 05 07 10
#   and EuRoC V2_02 are never rendered here):
#     train: KITTI 00 01 02 06 08 09, first KITTI_FRAMES (800) frames each (spline,
#            synthesized 100 Hz IMU, street world, seed 500+drive); EuRoC V1_01 V1_02
#            V2_01 V2_03 MH_05, first EUROC_FRAMES (900) frames each (real 200 Hz IMU,
#            room world, seeds 601..605)                     -> about 9,300 pairs
#     val:   KITTI 04 (whole drive, 271 frames; seed 504) and EuRoC V1_03 (first 400
#            frames; seed 611): train-split motions kept out of training
# Prefixes, not whole drives/flights, bound the retrain: 65 min wall for all four variants
# (two at a time, THREADS=1) measured on the 2 shared cores under heavy load from other jobs.
# One model per variant, shared by all profiles (the IMU window is resampled to a fixed
# count and carries its length, so 10 Hz / 100 Hz and 20 Hz / 200 Hz fit).
# Network and training settings: config/network/<variant>.yaml where it exists (vo.yaml:
# rotation weight 4 and mirrored samples), else config/network/default.yaml; seeds fixed (--seed 1).
#
# Usage: learned/train_shipped.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  a build with -DSSF_WITH_TORCH=ON (default: build)
#   WORK_DIR   data and logs (default: out/learned); existing data folders are reused.
# Env: EPOCHS (default from the config), THREADS (torch threads; 1 on a busy machine,
#      where OpenMP barriers stall), VARIANTS (default "vo direct soft hard"),
#      LOG_DIR (default WORK_DIR/logs), MODELS_DIR (where the trained .pt files are
#      copied; default learned/models, the shipped weights), SIM_ONLY=1 (the old pure-simulation recipe),
#      KITTI_FRAMES / EUROC_FRAMES (frames per real-motion train sequence),
#      RENDER_THREADS (ssf simulate --threads, default unset = 1 thread: two renders
#      run at a time), TRAIN_MAX_FRAMES (ssf train --max-frames),
#      ENCODER (flow-pretrained encoder, default out/flowpre/encoder.pt from
#      learned/pretrain_encoder.sh), ENCODER_VARIANTS (variants starting from it,
#      default "vo"; empty = all from scratch), DATA_ONLY=1 (render
#      and stop), SHARED_DATA (default $SSF_SHARED_DATA or ../shared/data beside the
#      repository), NETWORK_CONFIG (one config for every variant, e.g. paper.yaml; default
#      config/network/<variant>.yaml, else default.yaml).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
ssf="$build/tools/ssf"
data="$work/data"
models="${MODELS_DIR:-$here/learned/models}"
logs="${LOG_DIR:-$work/logs}"
mkdir -p "$data" "$logs" "$models"

tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
# DESIGN §7: glibc returns big tensors to the OS every step; tcmalloc keeps them.
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"  # no spinning on a shared machine

shared="${SHARED_DATA:-${SSF_SHARED_DATA:-$here/../shared/data}}"
kitti_frames="${KITTI_FRAMES:-800}"
euroc_frames="${EUROC_FRAMES:-900}"
render_threads=()
[ -n "${RENDER_THREADS:-}" ] && render_threads=(--threads "$RENDER_THREADS")

# Each job renders data/<name> unless it exists (written atomically by ssf simulate).
simulate() {  # profile seed duration
  local out="$data/$1_$2"
  if [ ! -d "$out" ]; then
    "$ssf" simulate --profile "$1" --seed "$2" --duration "$3" --resolution 128x64 "${render_threads[@]}" \
      --out "$out" > "$logs/sim_$1_$2.log" 2>&1
  fi
}
kitti() {  # drive seed max_frames: KITTI odometry drive along its real poses
  local out="$data/kitti_$1_f$3"
  if [ ! -d "$out" ]; then
    "$ssf" simulate --trajectory "$shared/kitti_odometry_poses/$1.txt" --times "$shared/kitti_odometry_poses/times_$1.txt" \
      --seed "$2" --max-frames "$3" --resolution 128x64 "${render_threads[@]}" --out "$out" > "$logs/sim_kitti_$1.log" 2>&1
  fi
}
euroc() {  # flight seed max_frames: EuRoC flight with its real IMU
  local out="$data/euroc_$1_f$3"
  if [ ! -d "$out" ]; then
    "$ssf" simulate --trajectory "$shared/euroc/$1" --seed "$2" --max-frames "$3" --resolution 128x64 \
      "${render_threads[@]}" --out "$out" > "$logs/sim_euroc_$1.log" 2>&1
  fi
}
dir_of() {  # job -> folder it renders
  set -- $1
  case "$1" in
    kitti) echo "$data/kitti_$2_f$4" ;;
    euroc) echo "$data/euroc_$2_f$4" ;;
    *) echo "$data/$1_$2" ;;
  esac
}
run_job() {
  set -- $1
  case "$1" in
    kitti | euroc) "$@" ;;
    *) simulate "$@" ;;
  esac
}
train_jobs=("car 101 60" "car 102 60" "handheld 201 60" "handheld 202 60" "mav 301 30" "mav 302 30" "mav 303 30")
val_jobs=("car 111 20" "handheld 211 20" "mav 311 10")
if [ "${SIM_ONLY:-0}" != 1 ]; then
  for drive in 00 01 02 06 08 09; do train_jobs+=("kitti $drive $((500 + 10#$drive)) $kitti_frames"); done
  seed=601
  for flight in V1_01_easy_excerpt V1_02_medium_imu_gt V2_01_easy_imu_gt V2_03_difficult_imu_gt MH_05_difficult_imu_gt; do
    train_jobs+=("euroc $flight $seed $euroc_frames"); seed=$((seed + 1))
  done
  val_jobs+=("kitti 04 504 271" "euroc V1_03_difficult_imu_gt 611 400")
fi
# Two renders at a time (the machine has two cores).
running=0
for job in "${val_jobs[@]}" "${train_jobs[@]}"; do
  run_job "$job" &
  running=$((running + 1))
  if [ "$running" -ge 2 ]; then wait -n; running=$((running - 1)); fi
done
wait
train=() val=()
for job in "${train_jobs[@]}"; do train+=("$(dir_of "$job")"); done
for job in "${val_jobs[@]}"; do val+=("$(dir_of "$job")"); done
for d in "${train[@]}" "${val[@]}"; do [ -d "$d" ] || { echo "missing $d (see $logs/sim_*.log)" >&2; exit 1; }; done
[ "${DATA_ONLY:-0}" = 1 ] && exit 0

epochs_arg=()
[ -n "${EPOCHS:-}" ] && epochs_arg=(--epochs "$EPOCHS")
[ -n "${THREADS:-}" ] && epochs_arg+=(--threads "$THREADS")
# TRAIN_MAX_FRAMES cuts every sequence (train and val) to its first N frames (ssf train
# --max-frames): a cheaper retrain from the same rendered folders.
[ -n "${TRAIN_MAX_FRAMES:-}" ] && epochs_arg+=(--max-frames "$TRAIN_MAX_FRAMES")
encoder_file="${ENCODER:-$here/out/flowpre/encoder.pt}"
if [ -n "${ENCODER_VARIANTS-vo}" ] && [ ! -e "$encoder_file" ]; then
  echo "missing the flow-pretrained encoder $encoder_file: run learned/pretrain_encoder.sh $build first" \
       "(or ENCODER_VARIANTS= to train every variant from scratch)" >&2
  exit 1
fi
for variant in ${VARIANTS:-vo direct soft hard}; do
  start=$(date +%s)
  resume=()
  # RESUME=1 continues from the last epoch checkpoint (seeds derive from (seed, epoch)
  # and the optimizer state is saved, so this matches an uninterrupted run).
  [ "${RESUME:-0}" = 1 ] && [ -e "$work/$variant.pt.ckpt" ] && resume=(--resume "$work/$variant.pt.ckpt")
  # The vision-only model starts from the flow-pretrained encoder (learned/pretrain_encoder.sh):
  # from scratch it collapses to the mean motion; the inertial variants gained nothing
  # measurable from it (learned/README.md), so they train from scratch.
  encoder=()
  case " ${ENCODER_VARIANTS-vo} " in *" $variant "*) encoder=(--encoder "$encoder_file") ;; esac
  network_config="$here/config/network/default.yaml"
  [ -e "$here/config/network/$variant.yaml" ] && network_config="$here/config/network/$variant.yaml"
  "$ssf" train --config "${NETWORK_CONFIG:-$network_config}" --variant "$variant" --seed 1 "${epochs_arg[@]}" "${resume[@]}" "${encoder[@]}" \
    --data "${train[@]}" --val "${val[@]}" --out "$work/$variant.pt" 2>"$logs/train_$variant.progress" \
    | tee -a "$logs/train_$variant.log"
  echo "$variant: $(( $(date +%s) - start )) s" | tee -a "$logs/times.txt"
  cp "$work/$variant.pt" "$models/$variant.pt"
done
du -ch "$models"/*.pt | tail -1
