#!/usr/bin/env bash
# End-to-end speed of `ssf run -e msckf` from disk, as a user runs it: whole process
# (dataset reading, PNG decode, KLT, filter) on 752x480 rendered sequences, 60 s MAV and
# car, ground-truth start, pinned to one core. Prints per binary and sequence the CPU
# time per frame (user + sys over camera frames), the stages' mean ms (image_load,
# frontend, filter: the run's diagnostics) and the ATE (posyaw). Give the landed build
# as the first binary to get the ratio of the others against it, measured in the same
# session on the same machine.
# Usage: tools/msckf_speed.sh OUT_DIR SSF [SSF...]      (e.g. base/build/tools/ssf build/tools/ssf)
# Environment: CORE (default 0) pins the runs, REPS (default 3) repeats each and keeps the
# median, SEQUENCES (default "mav car").
set -euo pipefail
out=${1:?output dir}
shift
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR SSF [SSF...]" >&2; exit 2; }
core=${CORE:-0}
reps=${REPS:-3}
mkdir -p "$out"
declare -A seeds=([mav]=4242 [car]=4243)

for profile in ${SEQUENCES:-mav car}; do
  seq="$out/${profile}752"
  if [ ! -d "$seq" ]; then
    echo "msckf_speed: rendering $seq (60 s, 752x480; a few minutes)" >&2
    "$1" simulate --profile "$profile" --seed "${seeds[$profile]}" --duration 60 --resolution 752x480 \
      --threads 0 --out "$seq" >/dev/null
  fi
done

for profile in ${SEQUENCES:-mav car}; do
  seq="$out/${profile}752"
  base_cpu=""
  for ssf in "$@"; do
    tag=$(echo "$ssf" | tr '/.' '__')
    cpus=()
    for rep in $(seq "$reps"); do
      /usr/bin/time -o "$out/time.txt" -f "%U %S" taskset -c "$core" "$ssf" run -e msckf "$seq" --init ground-truth \
        --out "$out/$profile.$tag.tum" --diagnostics "$out/$profile.$tag.json" >/dev/null 2>&1
      cpus+=("$(awk '{print $1 + $2}' "$out/time.txt")")
    done
    "$ssf" evaluate --gt "$seq/mav0/state_groundtruth_estimate0/data.csv" --gt-format euroc \
      --est "$out/$profile.$tag.tum" --est-format tum --align posyaw --json "$out/$profile.$tag.eval.json" >/dev/null
    python3 - "$profile" "$ssf" "$out/$profile.$tag.json" "$out/$profile.$tag.eval.json" "$out/ms.txt" \
      "${base_cpu:-}" "${cpus[@]}" <<'PY'
import json, statistics, sys
profile, ssf, diag, ev, ms_file, base = sys.argv[1:7]
cpu = statistics.median(float(c) for c in sys.argv[7:])
d, e = json.load(open(diag)), json.load(open(ev))
ms = 1000.0 * cpu / d["frames"]
stages = ", ".join(f"{k} {v:.2f}" for k, v in sorted(d["timings_ms"].items()))
ratio = f"  x{float(base) / ms:.2f} vs the first" if base else ""
print(f"{profile} {ssf}: {ms:.2f} ms CPU per frame ({1000.0 / ms:.0f} frames/s){ratio}; stages [ms]: {stages}; "
      f"ATE {e['metrics']['ate']['translation']['rmse']:.4f} m; failures {d['failures']}")
open(ms_file, "w").write(f"{ms}\n")
PY
    [ -n "$base_cpu" ] || base_cpu=$(cat "$out/ms.txt")
  done
done
