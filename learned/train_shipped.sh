#!/usr/bin/env bash
# Reproduces the shipped weights learned/models/{vo,direct,soft,hard}.pt: one recipe for
# every variant (config/network/default.yaml; the variants differ only in their fusion),
# on the data of learned/render_training_data.sh (about 170,000 frame pairs from 160
# simulated worlds and the whole KITTI / EuRoC train-split drives and flights).
#
# Resumable: each variant checkpoints every epoch (WORK_DIR/<variant>.pt.ckpt) and a
# stopped run continues from its checkpoint when the script is run again (the seeds
# derive from (seed, epoch), so the result is the uninterrupted run's). A finished
# variant leaves WORK_DIR/<variant>.done and is skipped (FORCE=1 retrains it).
#
# Usage: learned/train_shipped.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  a build with -DSSF_WITH_TORCH=ON (default: build)
#   WORK_DIR   models, logs and (unless DATA_DIR is set) data/ (default: out/learned)
# Env: VARIANTS (default "vo direct soft hard", trained one after another), THREADS (torch
#      threads, default 1: run two chains side by side on two cores), EPOCHS, MAX_PAIRS
#      (ssf train --max-pairs), NETWORK_CONFIG (default config/network/default.yaml),
#      DATA_DIR (default WORK_DIR/data), MODELS_DIR (where finished models are copied;
#      default learned/models), ENCODER (a flow-pretrained encoder for every variant;
#      default none), SSF (the binary; default BUILD_DIR/tools/ssf), FORCE=1.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
ssf="${SSF:-$build/tools/ssf}"
data="${DATA_DIR:-$work/data}"
models="${MODELS_DIR:-$here/learned/models}"
logs="$work/logs"
config="${NETWORK_CONFIG:-$here/config/network/default.yaml}"
mkdir -p "$logs" "$models"

tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
# glibc returns big tensors to the OS every step; tcmalloc keeps them (2x faster steps).
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"  # no spinning on a shared machine

[ -e "$data/train.list" ] || SSF="$ssf" "$here/learned/render_training_data.sh" "$build" "$data"

args=(--config "$config" --seed 1 --threads "${THREADS:-1}" --data-list "$data/train.list" --val-list "$data/val.list")
[ -n "${EPOCHS:-}" ] && args+=(--epochs "$EPOCHS")
[ -n "${MAX_PAIRS:-}" ] && args+=(--max-pairs "$MAX_PAIRS")
[ -n "${ENCODER:-}" ] && args+=(--encoder "$ENCODER")
for variant in ${VARIANTS:-vo direct soft hard}; do
  out="$work/$variant.pt"
  if [ -e "$work/$variant.done" ] && [ "${FORCE:-0}" != 1 ]; then echo "$variant: done ($out)"; continue; fi
  resume=()
  [ -e "$out.ckpt" ] && [ "${FORCE:-0}" != 1 ] && resume=(--resume "$out.ckpt")
  start=$(date +%s)
  "$ssf" train "${args[@]}" --variant "$variant" "${resume[@]}" --out "$out" \
    2> "$logs/train_$variant.progress" | tee -a "$logs/train_$variant.log"
  echo "$variant: $(( $(date +%s) - start )) s${resume:+ (resumed)}" | tee -a "$logs/times.txt"
  touch "$work/$variant.done"
  cp "$out" "$models/$variant.pt"
done
du -ch "$models"/*.pt | tail -1
