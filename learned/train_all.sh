#!/usr/bin/env bash
# Everything behind the shipped weights and the learning curves, as two chains side by
# side on two cores (one torch thread each; learned/models/README.md):
#   chain 1: soft, hard on all the training data (learned/train_shipped.sh)
#   chain 2: the learning-curve subsets (learned/learning_curve.sh), then vo, direct
# Rerun the same command after a stop: finished runs are skipped, stopped ones resume
# from their last epoch checkpoint. Logs: WORK_DIR/chain1.log, chain2.log.
#
# Usage: learned/train_all.sh [BUILD_DIR] [WORK_DIR]
# Env: SSF (the binary; default a copy of BUILD_DIR/tools/ssf in WORK_DIR/bin, so a rebuild
#      cannot change a run half-way), MODELS_DIR (default WORK_DIR/models: copy them to
#      learned/models after checking them), CURVE_RUNS (learning_curve.sh's RUNS).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
mkdir -p "$work/bin"
if [ -z "${SSF:-}" ]; then
  [ -e "$work/bin/ssf" ] || cp "$build/tools/ssf" "$work/bin/ssf"
  SSF="$work/bin/ssf"
fi
export SSF THREADS=1 MODELS_DIR="${MODELS_DIR:-$work/models}"
[ -e "$work/data/train.list" ] || "$here/learned/render_training_data.sh" "$build" "$work/data"
VARIANTS="soft hard" "$here/learned/train_shipped.sh" "$build" "$work" > "$work/chain1.log" 2>&1 &
{
  RUNS="${CURVE_RUNS:-soft:4000 soft:13000 soft:50000 vo:4000 vo:13000 vo:50000}" \
    "$here/learned/learning_curve.sh" "$build" "$work"
  VARIANTS="vo direct" "$here/learned/train_shipped.sh" "$build" "$work"
} > "$work/chain2.log" 2>&1 &
echo "training in the background: $work/chain1.log, $work/chain2.log" \
     "(progress: $work/logs/*.progress, $work/curve/logs/*.progress)"
wait
