#!/bin/sh
# `ssf degrade` on the real EuRoC excerpt, then `ssf inspect` on what it wrote.
# Usage: degrade_cli_test.sh SSF_BINARY SHARED_DATA_DIR SCRATCH_DIR. Exit 77 = skipped.
set -eu
ssf="$1"
excerpt="$2/euroc/V1_01_easy_excerpt"
scratch="$3"
if [ ! -d "$excerpt" ]; then
  echo "real data not found: $excerpt (expected under ../shared/data or \$SSF_SHARED_DATA); skipping"
  exit 77
fi
rm -rf "$scratch"
mkdir -p "$scratch"
out="$scratch/deg"

"$ssf" degrade "$excerpt" --preset all --seed 3 --out "$out"
test -f "$out/labels.csv"
test -f "$out/degradations.yaml"
test -f "$out/mav0/cam0/data.csv"
test -f "$out/mav0/imu0/data.csv"
# One label row per clean frame (95 in the excerpt).
rows=$(grep -vc '^#' "$out/labels.csv")
[ "$rows" -eq 95 ] || { echo "labels.csv has $rows rows, expected 95"; exit 1; }
# Kept frames = clean frames minus missing_image rows; the folder holds exactly those PNGs.
missing=$(grep -c 'missing_image' "$out/labels.csv" || true)
pngs=$(ls "$out/mav0/cam0/data" | grep -c '\.png$')
[ "$pngs" -eq $((95 - missing)) ] || { echo "$pngs images, expected $((95 - missing))"; exit 1; }

"$ssf" inspect "$out"

# Same seed -> same bytes; another seed -> other labels.
"$ssf" degrade "$excerpt" --preset all --seed 3 --out "$scratch/again" > /dev/null
diff -r "$out" "$scratch/again"
"$ssf" degrade "$excerpt" --preset all --seed 4 --out "$scratch/other" > /dev/null
if cmp -s "$out/labels.csv" "$scratch/other/labels.csv"; then echo "seed 4 gave the labels of seed 3"; exit 1; fi

# Bad input fails with a message naming the key, exit code 2, and leaves no folder.
printf 'occlusion:\n  probabilty: 0.1\n' > "$scratch/bad.yaml"
set +e
"$ssf" degrade "$excerpt" --config "$scratch/bad.yaml" --out "$scratch/bad_out" 2> "$scratch/bad.err"
code=$?
set -e
[ "$code" -eq 2 ] || { echo "bad config exit code $code, expected 2"; exit 1; }
grep -q 'occlusion.probabilty' "$scratch/bad.err"
[ ! -e "$scratch/bad_out" ]
rm -rf "$scratch"
echo "degrade + inspect OK"
