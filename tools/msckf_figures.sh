#!/usr/bin/env bash
# The MSCKF's figures on rendered simulated data (issue 6), for every profile:
#  1. clean 60 s at 256x128 from ground truth: ATE (posyaw) and t_rel over segments of
#     10..80 % of the path length (KITTI's 100..800 m fitted to a short sequence);
#  2. the `all` degradation preset with three seeds: the run finishes, failures counted;
#  3. static initialization on a 20 s sequence with a 1.5 s still start (still_start_s)
#     and on the same profile without one (the initializer must not fire while moving).
# Usage: tools/msckf_figures.sh BUILD_DIR OUT_DIR [SEED] [PROFILES...]
# Simulated folders are reused when present. Prints one summary line per run.
# Environment: PARTS (default "clean all static") picks the parts; RUN_ARGS is added to
# every `ssf run` (e.g. RUN_ARGS="--frontend-config config/frontends/klt_256x128.yaml").
set -euo pipefail
build=${1:?build dir}
out=${2:?output dir}
seed=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
profiles=${*:-mav car handheld}
ssf="$build/tools/ssf"
parts=${PARTS:-clean all static}
read -r -a run_args <<< "${RUN_ARGS:-}"
has_part() { [[ " $parts " == *" $1 "* ]]; }
config_dir="$(cd "$(dirname "$0")/.." && pwd)/config/simulator"
mkdir -p "$out"

simulate() {  # profile seed duration folder [config]
  [ -d "$4" ] && return 0
  local config=()
  [ $# -ge 5 ] && config=(--config "$5")
  "$ssf" simulate --profile "$1" --seed "$2" --duration "$3" --resolution 256x128 --out "$4" "${config[@]}" >/dev/null
}

evaluate() {  # dataset trajectory json
  local gt="$1/mav0/state_groundtruth_estimate0/data.csv" length lengths
  length=$("$ssf" evaluate --gt "$gt" --gt-format euroc --est "$2" --est-format tum --align posyaw |
           sed -n 's/.*path \([0-9.]*\) m.*/\1/p')
  lengths=$(awk -v L="$length" 'BEGIN { for (k = 1; k <= 8; ++k) printf "%d ", (L * k / 10 < 1 ? 1 : L * k / 10 + 0.5) }')
  # shellcheck disable=SC2086
  "$ssf" evaluate --gt "$gt" --gt-format euroc --est "$2" --est-format tum --align posyaw \
      --kitti-lengths $lengths --kitti-step 1 --json "$3" | grep -E "^(KITTI|ATE)" | tr '\n' ' '
  echo "(path ${length} m, segments ${lengths}m)"
}

failures() { sed -n 's/^  "failures": \([0-9]*\),*/\1/p' "$1"; }

for profile in $profiles; do
  data="$out/${profile}_60s_seed${seed}"
  simulate "$profile" "$seed" 60 "$data"
  if has_part clean; then
    "$ssf" run -e msckf "$data" --init ground-truth "${run_args[@]}" --out "$out/$profile.tum" --diagnostics "$out/$profile.json" >/dev/null
    echo "$profile clean 60 s: $(evaluate "$data" "$out/$profile.tum" "$out/${profile}_eval.json") failures $(failures "$out/$profile.json")"
  fi
  if has_part all; then
    for s in 1 2 3; do
      "$ssf" run -e msckf "$data" --init ground-truth --degrade all --seed "$s" "${run_args[@]}" --out "$out/${profile}_all$s.tum" \
          --diagnostics "$out/${profile}_all$s.json" >/dev/null
      echo "$profile all seed $s: $(evaluate "$data" "$out/${profile}_all$s.tum" "$out/${profile}_all${s}_eval.json") failures $(failures "$out/${profile}_all$s.json")"
    done
  fi
  has_part static || continue
  still="$out/${profile}_still_start.yaml"
  sed 's/^still_start_s:.*/still_start_s: 1.5/' "$config_dir/$profile.yaml" > "$still"
  simulate "$profile" "$seed" 20 "$out/${profile}_20s_still" "$still"
  simulate "$profile" "$seed" 20 "$out/${profile}_20s_moving"
  for kind in still moving; do
    "$ssf" run -e msckf "$out/${profile}_20s_$kind" --init static "${run_args[@]}" --out "$out/${profile}_static_$kind.tum" \
        --diagnostics "$out/${profile}_static_$kind.json" >/dev/null 2>&1
    json="$out/${profile}_static_$kind.json"
    init=$(sed -n 's/^  "initialized_at_s": \(.*\),/\1/p' "$json")
    rejected=$(sed -n 's/^ *"static_init_rejected_visually": \([0-9.]*\),*/\1/p' "$json")
    line="$profile --init static, $kind start: initialized at ${init} s (IMU clock; the sequence starts at 1e9 s),"
    line="$line frames the image vetoed ${rejected}, failures $(failures "$json")"
    if [ "$init" != "null" ]; then
      line="$line; $(evaluate "$out/${profile}_20s_$kind" "$out/${profile}_static_$kind.tum" "$out/${profile}_static_${kind}_eval.json")"
    fi
    echo "$line"
  done
done
