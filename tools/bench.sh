#!/usr/bin/env bash
# Every benchmark in one place: builds the Google Benchmark targets in bench/, runs each
# with repetitions, and writes the medians as one Markdown table (out/bench/summary.md)
# plus the raw JSON per target. Run on an otherwise idle machine; figures are medians.
#   bash tools/bench.sh [BUILD_DIR] [REPETITIONS] [FILTER_REGEX]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
reps="${2:-5}"
filter="${3:-.}"
out=out/bench
mkdir -p "$out"
# Bench targets this build configured (the learned one only exists with libtorch).
targets=$(cmake --build "$build" --target help | grep -o 'ssf_[a-z_]*_bench' | sort -u)
cmake --build "$build" -j"${SSF_JOBS:-2}" --target $targets
tcmalloc=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
[ -e "$tcmalloc" ] && export LD_PRELOAD="$tcmalloc"
export OMP_WAIT_POLICY=PASSIVE
for t in $targets; do
  [ -x "$build/bench/$t" ] || continue
  echo "bench: $t"
  "$build/bench/$t" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_filter="$filter" --benchmark_out="$out/$t.json.tmp" --benchmark_out_format=json > /dev/null
  mv "$out/$t.json.tmp" "$out/$t.json"
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
rows = []
for name in sorted(os.listdir(out)):
    if not name.endswith('.json'):
        continue
    data = json.load(open(os.path.join(out, name)))
    for b in data.get('benchmarks', []):
        if b.get('aggregate_name') != 'median':
            continue
        counters = {k: v for k, v in b.items() if k not in (
            'name', 'family_index', 'per_family_instance_index', 'run_name', 'run_type', 'repetitions',
            'threads', 'aggregate_name', 'aggregate_unit', 'iterations', 'real_time', 'cpu_time', 'time_unit',
            'repetition_index')}
        extra = ', '.join(f'{k} {v:.4g}' for k, v in counters.items() if isinstance(v, (int, float)))
        rows.append(f"| {name[:-5]} | {b['run_name']} | {b['real_time']:.4g} {b['time_unit']} | "
                    f"{b['cpu_time']:.4g} {b['time_unit']} | {extra} |")
tmp = os.path.join(out, 'summary.md.tmp')
with open(tmp, 'w') as f:
    f.write('| target | benchmark | wall (median) | CPU (median) | counters (median) |\n|---|---|---|---|---|\n')
    f.write('\n'.join(rows) + '\n')
os.replace(tmp, os.path.join(out, 'summary.md'))
print(f"bench: {len(rows)} medians -> {out}/summary.md")
PY
