#!/usr/bin/env bash
# Learning curves of the selective-fusion network (learned/README.md, "Learning curves"):
# the validation error of each variant against the number of distinct training pairs.
# Each point trains the shipped recipe (config/network/default.yaml) on a nested, seeded
# random subset of the training data of learned/render_training_data.sh (ssf train
# --max-pairs: every subset is drawn evenly from all sequences, and a smaller one is
# contained in a larger one), with an epoch budget that shrinks as the data grows
# (EPOCHS_FOR below), early stopping as in the recipe. The point at all the data is the
# shipped model's own training run (learned/train_shipped.sh), read from its curve file.
#
# Usage: learned/learning_curve.sh [BUILD_DIR] [WORK_DIR]
#   WORK_DIR default out/learned (data/, the shipped runs' *.pt.curve.csv, curve/ for the
#   subset runs). Every run checkpoints each epoch and resumes when the script is rerun.
# Env: RUNS (default "soft:4000 soft:13000 soft:50000 vo:4000 vo:13000 vo:50000"; a
#      point is VARIANT:PAIRS[:CONFIG_NAME], CONFIG_NAME a file in config/network/ for a
#      capacity point), THREADS (default 1), SSF, SUMMARY_ONLY=1 (table and plot from
#      the runs so far).
# Writes WORK_DIR/curve/learning_curve.csv and learning_curve.png.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$here/out/learned}"
ssf="${SSF:-$build/tools/ssf}"
data="$work/data"
curve="$work/curve"
mkdir -p "$curve/logs"
tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
if [ -e "$tcmalloc" ]; then export LD_PRELOAD="$tcmalloc"; fi
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

# About 600k pairs seen per run, within 8-30 epochs: small sets get the epochs to converge.
epochs_for() { local e=$(( (600000 + $1 - 1) / $1 )); ((e < 8)) && e=8; ((e > 30)) && e=30; echo "$e"; }

train_point() {  # variant pairs config_name
  local name="$1_$2_$3" out="$curve/$1_$2_$3.pt"
  [ -e "$curve/$name.done" ] && return 0
  local resume=()
  [ -e "$out.ckpt" ] && resume=(--resume "$out.ckpt")
  "$ssf" train --config "$here/config/network/$3.yaml" --variant "$1" --seed 1 --threads "${THREADS:-1}" \
    --max-pairs "$2" --epochs "$(epochs_for "$2")" --data-list "$data/train.list" --val-list "$data/val.list" \
    "${resume[@]}" --out "$out" 2> "$curve/logs/$name.progress" >> "$curve/logs/$name.log"
  touch "$curve/$name.done"
}

if [ "${SUMMARY_ONLY:-0}" != 1 ]; then
  [ -e "$data/train.list" ] || { echo "no $data/train.list: run learned/render_training_data.sh first" >&2; exit 1; }
  for point in ${RUNS:-soft:4000 soft:13000 soft:50000 vo:4000 vo:13000 vo:50000}; do
    IFS=: read -r variant pairs config_name <<< "$point"
    start=$(date +%s)
    train_point "$variant" "$pairs" "${config_name:-default}"
    echo "$point: $(( $(date +%s) - start )) s" >> "$curve/logs/times.txt"
  done
fi

# Summary: the best epoch (lowest validation loss) of each finished or running point.
best_row() {  # curve.csv -> "epochs best_epoch val_t val_r val_deg_t val_deg_r"
  awk -F, 'NR > 1 { n++; if (best == "" || $3 < best) { best = $3; row = $1 " " $4 " " $5 " " $6 " " $7 } }
           END { if (n) print n, row }' "$1"
}
pairs_of() {  # the "training on N frame pairs" line of a run's log
  grep -m1 -o 'training on [0-9]* frame pairs' "$1" 2>/dev/null | awk '{print $3}'
}
table="$curve/learning_curve.csv"
{
  echo "variant,config,pairs,epochs_run,best_epoch,val_t_m,val_r_deg,val_degraded_t_m,val_degraded_r_deg,finished"
  for f in "$curve"/*.pt.curve.csv; do
    [ -e "$f" ] || continue
    base="$(basename "$f" .pt.curve.csv)"
    IFS=_ read -r variant _ config_name <<< "$base"
    pairs="$(pairs_of "$curve/logs/$base.log")"
    finished=no; [ -e "$curve/$base.done" ] && finished=yes
    [ -n "$pairs" ] && echo "$variant,$config_name,$pairs,$(best_row "$f" | tr ' ' ,),$finished"
  done
  for variant in vo direct soft hard; do
    f="$work/$variant.pt.curve.csv"
    [ -e "$f" ] || continue
    pairs="$(pairs_of "$work/logs/train_$variant.log")"
    finished=no; [ -e "$work/$variant.done" ] && finished=yes
    [ -n "$pairs" ] && echo "$variant,default,$pairs,$(best_row "$f" | tr ' ' ,),$finished"
  done
} > "$table.tmp"
mv "$table.tmp" "$table"
column -s, -t < "$table"

command -v gnuplot > /dev/null || { echo "no gnuplot: table only" >&2; exit 0; }
grep -q ',yes$' "$table" || { echo "no finished run yet: table only" >&2; exit 0; }
# Finished runs only, one data block per (variant, config), sorted by pairs; a fixed style
# per variant (vo dashed, the inertial variants solid), open points for another config.
plot_data="$curve/learning_curve.dat"
clauses_t=() clauses_r=()
color_of() { case "$1" in vo) echo "#E69F00" ;; direct) echo "#56B4E9" ;; soft) echo "#009E73" ;; *) echo "#CC79A7" ;; esac; }
for series in $(awk -F, 'NR > 1 && $10 == "yes" { print $1 "_" $2 }' "$table" | sort -u); do
  variant="${series%%_*}" config_name="${series#*_}"
  awk -F, -v v="$variant" -v c="$config_name" 'NR > 1 && $1 == v && $2 == c && $10 == "yes" { print $3, $6, $7 }' "$table" \
    | sort -n > "$plot_data.$series"
  dash=1; [ "$variant" = vo ] && dash=2
  point=7; title="$variant"
  if [ "$config_name" != default ]; then point=6; title="$variant ($config_name)"; fi
  style="w lp lw 2 pt $point ps 1.3 dt $dash lc rgb \"$(color_of "$variant")\" t \"$title\""
  clauses_t+=("\"$plot_data.$series\" u 1:2 $style")
  clauses_r+=("\"$plot_data.$series\" u 1:3 $style")
done
join_clauses() { local IFS=,; echo "$*"; }
{
  echo 'set terminal pngcairo size 1100,450 font ",11"'
  echo "set output \"$curve/learning_curve.png.tmp\""
  echo 'set multiplot layout 1,2 title "Validation error at the best epoch against distinct training pairs"'
  echo 'set logscale x'
  echo 'set grid'
  echo 'set key top right'
  echo 'set xlabel "distinct training pairs"'
  echo 'set ylabel "per-frame translation error [m]"'
  echo "plot $(join_clauses "${clauses_t[@]}")"
  echo 'set ylabel "per-frame rotation error [deg]"'
  echo "plot $(join_clauses "${clauses_r[@]}")"
  echo 'unset multiplot'
} > "$curve/learning_curve.gp"
gnuplot "$curve/learning_curve.gp"
mv "$curve/learning_curve.png.tmp" "$curve/learning_curve.png"
echo "plot: $curve/learning_curve.png"
