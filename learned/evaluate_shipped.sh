#!/usr/bin/env bash
# Per-frame errors of learned models on HELD-OUT test data (never used for training or
# validation by learned/train_shipped.sh), all rendered at 128x64:
#   real motion: KITTI 05 (first KITTI_TEST_FRAMES = 500 frames, seed 505; synthesized
#     IMU) and EuRoC V2_02_medium (first EUROC_TEST_FRAMES = 600 frames, seed 612; real IMU);
#   simulated profiles (new worlds): car seed 91 (20 s), handheld seed 92 (20 s), mav seed
#     93 (10 s) -- so a model trained on real motions is also checked on the old profiles;
# clean and with the "all" degradation preset (seed 1). Each model runs as neural
# odometry (`ssf run --estimator neural-<variant> --init ground-truth`), and `ssf evaluate`
# scores the paper's metric: mean absolute error of the per-frame relative translation [m]
# and rotation [deg] (frame_to_frame; invariant to the trajectory's alignment).
#
# Usage: learned/evaluate_shipped.sh [BUILD_DIR] [WORK_DIR] [MODEL_DIR]
#   MODEL_DIR  holds {vo,direct,soft,hard}.pt (default: learned/models)
# Env: VARIANTS, JOBS (parallel runs, default 2), TAG (results name, default "models"),
#      SEQUENCES_LIST (a file of ASL folders, one per line, to score instead of the test
#      data above, e.g. out/learned/data/val.list for a per-sequence validation breakdown),
#      CONDITIONS (default "clean all"), SSF (the binary; default BUILD_DIR/tools/ssf).
# Writes WORK_DIR/eval/<TAG>.tsv: variant, sequence, condition, t [m], r [deg].
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
models="${3:-$here/learned/models}"
ssf="${SSF:-$build/tools/ssf}"
shared="${SHARED_DATA:-${SSF_SHARED_DATA:-$here/../shared/data}}"
kitti_frames="${KITTI_TEST_FRAMES:-500}"
euroc_frames="${EUROC_TEST_FRAMES:-600}"
tag="${TAG:-models}"
test_data="$work/test_data"
runs="$work/eval/$tag"
mkdir -p "$test_data" "$runs"

tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

if [ -n "${SEQUENCES_LIST:-}" ]; then
  mapfile -t sequences < "$SEQUENCES_LIST"
else
kitti05="$test_data/kitti_05_f$kitti_frames"
v202="$test_data/euroc_V2_02_f$euroc_frames"
[ -d "$kitti05" ] || "$ssf" simulate --trajectory "$shared/kitti_odometry_poses/05.txt" \
  --times "$shared/kitti_odometry_poses/times_05.txt" --seed 505 --max-frames "$kitti_frames" --resolution 128x64 \
  --out "$kitti05" 2> "$test_data/kitti_05.log"
[ -d "$v202" ] || "$ssf" simulate --trajectory "$shared/euroc/V2_02_medium_imu_gt" --seed 612 \
  --max-frames "$euroc_frames" --resolution 128x64 --out "$v202" 2> "$test_data/euroc_V2_02.log"
sims=()
for job in "car 91 20" "handheld 92 20" "mav 93 10"; do
  set -- $job
  sims+=("$test_data/$1_$2")
  [ -d "$test_data/$1_$2" ] || "$ssf" simulate --profile "$1" --seed "$2" --duration "$3" --resolution 128x64 \
    --out "$test_data/$1_$2" 2> "$test_data/$1_$2.log"
done
sequences=("$kitti05" "$v202" "${sims[@]}")
fi
[ "${DATA_ONLY:-0}" = 1 ] && exit 0

one() {  # variant sequence_dir condition -> prints one TSV row
  local variant="$1" seq="$2" condition="$3" name
  name="$(basename "$seq")"
  local out="$runs/${variant}_${name}_${condition}"
  local degrade=()
  [ "$condition" = all ] && degrade=(--degrade all --seed 1)
  "$ssf" run "$seq" -e "neural-$variant" --init ground-truth --model "$models/$variant.pt" "${degrade[@]}" \
    -o "$out.tum" > "$out.run.log" 2>&1
  "$ssf" evaluate --gt "$seq/mav0/state_groundtruth_estimate0/data.csv" --gt-format euroc --est "$out.tum" \
    --est-format tum > "$out.eval.txt" 2>&1
  # "paper MAE: translation 0.225 m, rotation 0.187 deg (...)"
  local mae
  mae="$(sed -n 's/^paper MAE: translation \([^ ]*\) m, rotation \([^ ]*\) deg.*/\1\t\2/p' "$out.eval.txt")"
  printf '%s\t%s\t%s\t%s\n' "$variant" "$name" "$condition" "$mae" > "$out.row"
}
running=0
for variant in ${VARIANTS:-vo direct soft hard}; do
  for seq in "${sequences[@]}"; do
    for condition in ${CONDITIONS:-clean all}; do
      one "$variant" "$seq" "$condition" &
      running=$((running + 1))
      if [ "$running" -ge "${JOBS:-2}" ]; then wait -n; running=$((running - 1)); fi
    done
  done
done
wait
{
  printf 'variant\tsequence\tcondition\tt_mae_m\tr_mae_deg\n'
  for variant in ${VARIANTS:-vo direct soft hard}; do
    for seq in "${sequences[@]}"; do
      for condition in ${CONDITIONS:-clean all}; do cat "$runs/${variant}_$(basename "$seq")_${condition}.row"; done
    done
  done
} > "$work/eval/$tag.tsv"
cat "$work/eval/$tag.tsv"
