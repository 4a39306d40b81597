#!/usr/bin/env bash
# End-to-end: tactile texture import / train / eval / classify on generated CSVs (two
# classes: a 3 Hz and an 11 Hz sine on two channels), and the bad-input paths.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"

# rec NAME HZ FRAMES: time in ms at 100 Hz, channels a and b.
rec() {
  awk -v hz="$2" -v n="$3" -v seed="${#1}" 'BEGIN { srand(seed); print "ms,a,b";
    for (i = 0; i < n; i++) { t = i / 100.0;
      printf "%d,%.6f,%.6f\n", 10 * i, sin(6.2831853 * hz * t) + 0.05 * rand(), cos(6.2831853 * hz * t) }}' >"$tmp/raw/$1.csv"
}
mkdir -p "$tmp/raw"
for i in 1 2 3 4; do rec "low_$i" 3 120; rec "high_$i" 11 120; done
rec short_low 3 30

"$tactile" texture import --columns 't=ms*0.001,*' --label-from '^(low|high)_' --val-fraction 0.25 \
  --seed 1 "$tmp"/raw/low_*.csv "$tmp"/raw/high_*.csv -o "$tmp/ds" >/dev/null
grep -q '"recording_format": "series-csv"' "$tmp/ds/manifest.json"
grep -q '"split": "val"' "$tmp/ds/manifest.json"

"$tactile" texture train --data "$tmp/ds" -o "$tmp/model" --window 40 --stride 10 --hidden 8 \
  --epochs 60 --patience 60 --lr 0.02 --batch 8 --encoder -q >"$tmp/train.txt"
for f in model.json weights.pt preprocess.json training.json training.png; do
  [ -s "$tmp/model/$f" ] || { echo "missing model/$f"; exit 1; }
done
"$tactile" texture eval --model "$tmp/model" --data "$tmp/ds" --split train --json "$tmp/eval.json" \
  --confusion "$tmp/cm.png" >"$tmp/eval.txt"
grep -q '"accuracy": 1.0' "$tmp/eval.json" || { cat "$tmp/eval.txt" "$tmp/train.txt"; exit 1; }
[ -s "$tmp/cm.png" ]

# classify: windowed and streamed from stdin give the same lines.
"$tactile" texture classify --model "$tmp/model" --recording "$tmp/ds/high_1.csv" --format series-csv \
  --stride 20 -o "$tmp/windows.csv" 2>/dev/null
"$tactile" texture classify --model "$tmp/model" --stdin --stride 20 <"$tmp/ds/high_1.csv" >"$tmp/stream.csv"
[ "$(wc -l <"$tmp/windows.csv")" -eq 6 ]  # header + (120 - 40) / 20 + 1 windows
cut -d, -f1,2,4 "$tmp/windows.csv" | diff - <(cut -d, -f1,2,4 "$tmp/stream.csv")
[ "$(tail -n +2 "$tmp/windows.csv" | cut -d, -f4 | sort -u)" = high ]

# Decimation and centring are stored with the model: eval and classify apply them, streaming
# decimates as the windows do and refuses centred windows (they need the whole window).
"$tactile" texture train --data "$tmp/ds" -o "$tmp/model_d2" --window 20 --stride 5 --hidden 8 \
  --decimation 2 --epochs 20 --patience 20 --lr 0.02 --batch 8 -q >/dev/null
grep -q '"decimation": 2' "$tmp/model_d2/preprocess.json"
"$tactile" texture eval --model "$tmp/model_d2" --data "$tmp/ds" --split train --json "$tmp/eval_d2.json" >/dev/null
grep -q '"windows": 18' "$tmp/eval_d2.json"  # 6 training recordings x ((60 decimated - 20) / 20 + 1)
"$tactile" texture classify --model "$tmp/model_d2" --recording "$tmp/ds/low_1.csv" --format series-csv \
  --stride 10 -o "$tmp/windows_d2.csv" 2>/dev/null
"$tactile" texture classify --model "$tmp/model_d2" --stdin --stride 10 <"$tmp/ds/low_1.csv" >"$tmp/stream_d2.csv"
[ "$(wc -l <"$tmp/windows_d2.csv")" -eq 6 ]  # header + (60 - 20) / 10 + 1 windows
head -2 "$tmp/windows_d2.csv" | tail -1 | grep -q '^0,39,'  # 20 decimated = usable frames 0..39
cut -d, -f1,2,4 "$tmp/windows_d2.csv" | diff - <(cut -d, -f1,2,4 "$tmp/stream_d2.csv")
"$tactile" texture train --data "$tmp/ds" -o "$tmp/model_c" --window 40 --stride 10 --hidden 8 \
  --center --epochs 5 --batch 8 -q >/dev/null
grep -q '"center": true' "$tmp/model_c/preprocess.json"
"$tactile" texture classify --model "$tmp/model_c" --recording "$tmp/ds/low_1.csv" --format series-csv \
  -o "$tmp/windows_c.csv" 2>/dev/null
[ "$(wc -l <"$tmp/windows_c.csv")" -eq 4 ]
expect_error "trained on centred windows" "$tmp/stream_c.csv" texture classify --model "$tmp/model_c" \
  --stdin <"$tmp/ds/low_1.csv"
# Streaming writes its lines to stdout as windows complete: -o is refused, not ignored.
expect_error "redirect stdout" "$tmp/stream_o.csv" texture classify --model "$tmp/model" \
  --stdin -o "$tmp/stream_o.csv" <"$tmp/ds/low_1.csv"
# A field that is not a number names its line.
sed '5s/^\([^,]*\),[^,]*,/\1,abc,/' "$tmp/ds/low_1.csv" >"$tmp/bad_field.csv"
expect_error "stdin, line 5: 'abc' is not a finite number" "$tmp/none.csv" texture classify \
  --model "$tmp/model" --stdin <"$tmp/bad_field.csv"

# Bad input.
sed '1s/^ms,/t,/' "$tmp/raw/short_low.csv" >"$tmp/short.csv"  # a series CSV of 30 frames
expect_error "fewer than the 40 of a window" "$tmp/out.csv" texture classify --model "$tmp/model" \
  --recording "$tmp/short.csv" --format series-csv -o "$tmp/out.csv"
"$tactile" texture import --columns 't=ms*0.001,a' --label-from '^(low|high)_' "$tmp"/raw/low_*.csv \
  "$tmp"/raw/high_*.csv -o "$tmp/ds_a" >/dev/null
expect_error "trained for 2 channels, the data have 1" "$tmp/x.json" texture eval --model "$tmp/model" \
  --data "$tmp/ds_a" --json "$tmp/x.json"
"$tactile" texture import --columns 't=ms*0.001,*' "$tmp"/raw/low_*.csv -o "$tmp/ds_unlabelled" >/dev/null
expect_error "unlabelled" "$tmp/m2" texture train --data "$tmp/ds_unlabelled" -o "$tmp/m2" --window 40 -q
expect_error "no column 'c'" "$tmp/ds_bad" texture import --columns 't=ms,c' "$tmp/raw/low_1.csv" -o "$tmp/ds_bad"
echo "texture CLI: ok"
