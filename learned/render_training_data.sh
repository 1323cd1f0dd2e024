#!/usr/bin/env bash
# Renders the training and validation data of the shipped weights (learned/models/README.md)
# at 128x64, the default network input, and writes the folder lists train.list / val.list.
#
# Train (about 170,000 frame pairs):
#   simulated worlds: car 1001-1060 (90 s, 10 Hz), handheld 2001-2060 (90 s, 10 Hz),
#                     mav 3001-3040 (45 s, 20 Hz)                      -> about 144,000 pairs
#   KITTI train drives 00 01 02 06 08 09, WHOLE (spline through the real poses, synthesized
#   100 Hz IMU, street world, seed 500 + drive)                          -> about 17,000 pairs
#   EuRoC train flights V1_01 (excerpt) V1_02 V2_01 V2_03 MH_05, WHOLE (real 200 Hz IMU and
#   ground truth, room world, seeds 601-605)                            -> about 10,000 pairs
# Validation: simulated car 111-112 / handheld 211-212 (20 s), mav 311-312 (10 s); KITTI 04
# (whole, seed 504); EuRoC V1_03 (first 500 frames, seed 611): train-split motions kept
# out of training.
# Never rendered here: the test drives / flights (KITTI 05 07 10, EuRoC V2_02) and the
# experiments' worlds (simulator seeds 1-99 and 9001-9003; learned_test.yaml has the map).
#
# Usage: learned/render_training_data.sh [BUILD_DIR] [DATA_DIR]
#   BUILD_DIR default build; DATA_DIR default out/learned/data. Existing folders are kept
#   (ssf simulate writes each atomically), so a stopped run resumes where it was.
# Env: SSF (the ssf binary, default BUILD_DIR/tools/ssf), JOBS (parallel renders, default 2),
#      SHARED_DATA (default $SSF_SHARED_DATA or ../shared/data beside the repository),
#      SIM_WORLDS (worlds per simulated profile: car/handheld N, mav 2N/3; default 60),
#      RESOLUTION (default 128x64, the default network input; 256x128 for a network that
#      takes that size: render into another DATA_DIR).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
data="$(realpath -m "${2:-$here/out/learned/data}")"  # the lists name absolute folders
ssf="${SSF:-$build/tools/ssf}"
shared="${SHARED_DATA:-${SSF_SHARED_DATA:-$here/../shared/data}}"
jobs="${JOBS:-2}"
worlds="${SIM_WORLDS:-60}"
logs="$data/logs"
mkdir -p "$data" "$logs"

# One job per line: "sim PROFILE SEED SECONDS" | "kitti DRIVE SEED" | "euroc FLIGHT SEED [FRAMES]".
folder_of() {
  set -- $1
  case "$1" in
    sim) echo "$data/$2_$3_$4s" ;;
    kitti) echo "$data/kitti_$2" ;;
    euroc) echo "$data/euroc_$2${4:+_f$4}" ;;
  esac
}
render() {
  local out
  out="$(folder_of "$1")"
  [ -d "$out" ] && return 0
  set -- $1
  local args=(--seed "$3" --resolution "${RESOLUTION:-128x64}" --out "$out")
  case "$1" in
    sim) "$ssf" simulate --profile "$2" --duration "$4" "${args[@]}" ;;
    kitti) "$ssf" simulate --trajectory "$shared/kitti_odometry_poses/$2.txt" \
             --times "$shared/kitti_odometry_poses/times_$2.txt" "${args[@]}" ;;
    euroc) "$ssf" simulate --trajectory "$shared/euroc/$2" ${4:+--max-frames "$4"} "${args[@]}" ;;
  esac > "$logs/$(basename "$out").log" 2>&1
}

# Balanced so no rig dominates early stopping: about 1,200 simulated pairs, 270 KITTI, 500 EuRoC.
val_jobs=("sim car 111 20" "sim car 112 20" "sim handheld 211 20" "sim handheld 212 20" "sim mav 311 10"
          "sim mav 312 10" "kitti 04 504" "euroc V1_03_difficult_imu_gt 611 500")
train_jobs=()
for drive in 00 01 02 06 08 09; do train_jobs+=("kitti $drive $((500 + 10#$drive))"); done
seed=601
for flight in V1_01_easy_excerpt V1_02_medium_imu_gt V2_01_easy_imu_gt V2_03_difficult_imu_gt MH_05_difficult_imu_gt; do
  train_jobs+=("euroc $flight $seed"); seed=$((seed + 1))
done
for ((i = 1; i <= worlds; ++i)); do
  train_jobs+=("sim car $((1000 + i)) 90" "sim handheld $((2000 + i)) 90")
  if ((3 * i <= 2 * worlds)); then train_jobs+=("sim mav $((3000 + i)) 45"); fi
done

all=("${val_jobs[@]}" "${train_jobs[@]}")
done_count=0 running=0 start=$(date +%s)
for job in "${all[@]}"; do
  render "$job" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || { echo "a render failed: see $logs" >&2; exit 1; }
    running=$((running - 1)) done_count=$((done_count + 1))
    elapsed=$(( $(date +%s) - start ))
    printf '\r%d/%d sequences, %d s, ETA %d s ' "$done_count" "${#all[@]}" "$elapsed" \
      $(( elapsed * (${#all[@]} - done_count) / (done_count > 0 ? done_count : 1) )) >&2
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || { echo "a render failed: see $logs" >&2; exit 1; }
  running=$((running - 1))
done
echo >&2
for job in "${all[@]}"; do
  [ -d "$(folder_of "$job")" ] || { echo "missing $(folder_of "$job") (see $logs)" >&2; exit 1; }
done
# The lists are written last and atomically: their presence means the data is complete.
for kind in train val; do
  tmp="$data/.$kind.list.tmp"
  if [ "$kind" = train ]; then list=("${train_jobs[@]}"); else list=("${val_jobs[@]}"); fi
  for job in "${list[@]}"; do folder_of "$job"; done > "$tmp"
  mv "$tmp" "$data/$kind.list"
done
echo "$(wc -l < "$data/train.list") train and $(wc -l < "$data/val.list") validation sequences in $data"
