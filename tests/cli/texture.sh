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

"$tactile" texture train --model lstm --data "$tmp/ds" -o "$tmp/model" --window 40 --stride 10 --hidden 8 \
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
"$tactile" texture train --model lstm --data "$tmp/ds" -o "$tmp/model_d2" --window 20 --stride 5 --hidden 8 \
  --decimation 2 --epochs 20 --patience 20 --lr 0.02 --batch 8 -q >/dev/null
grep -q '"decimation": 2' "$tmp/model_d2/preprocess.json"
"$tactile" texture eval --model "$tmp/model_d2" --data "$tmp/ds" --split train --json "$tmp/eval_d2.json" >/dev/null
# eval windows at the training stride stored in the model (5), not at the window length:
grep -q '"windows": 54' "$tmp/eval_d2.json"  # 6 training recordings x ((60 decimated - 20) / 5 + 1)
grep -q '"stride": 5' "$tmp/model_d2/preprocess.json"
"$tactile" texture classify --model "$tmp/model_d2" --recording "$tmp/ds/low_1.csv" --format series-csv \
  --stride 10 -o "$tmp/windows_d2.csv" 2>/dev/null
"$tactile" texture classify --model "$tmp/model_d2" --stdin --stride 10 <"$tmp/ds/low_1.csv" >"$tmp/stream_d2.csv"
[ "$(wc -l <"$tmp/windows_d2.csv")" -eq 6 ]  # header + (60 - 20) / 10 + 1 windows
head -2 "$tmp/windows_d2.csv" | tail -1 | grep -q '^0,39,'  # 20 decimated = usable frames 0..39
cut -d, -f1,2,4 "$tmp/windows_d2.csv" | diff - <(cut -d, -f1,2,4 "$tmp/stream_d2.csv")
"$tactile" texture train --model lstm --data "$tmp/ds" -o "$tmp/model_c" --window 40 --stride 10 --hidden 8 \
  --center --epochs 5 --batch 8 -q >/dev/null
grep -q '"center": true' "$tmp/model_c/preprocess.json"
"$tactile" texture classify --model "$tmp/model_c" --recording "$tmp/ds/low_1.csv" --format series-csv \
  -o "$tmp/windows_c.csv" 2>/dev/null
[ "$(wc -l <"$tmp/windows_c.csv")" -eq 10 ]  # header + (120 - 40) / 10 + 1: the stored stride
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

# The default model without a validation split: spectral, 128-frame windows halved to 64
# for these 120-frame recordings (no selection to make).
"$tactile" texture import --columns 't=ms*0.001,*' --label-from '^(low|high)_' "$tmp"/raw/low_*.csv "$tmp"/raw/high_*.csv \
  -o "$tmp/ds_noval" >/dev/null
"$tactile" texture train --data "$tmp/ds_noval" -o "$tmp/model_default" -q >"$tmp/default.txt"
grep -q "no validation recordings" "$tmp/default.txt"
grep -q '"kind": "tactile-texture-spectral"' "$tmp/model_default/model.json"
grep -q '"window": 64' "$tmp/model_default/preprocess.json"
grep -q '"stride": 8' "$tmp/model_default/preprocess.json"
[ ! -e "$tmp/model_default/selection.json" ]
# With a validation split the default is --model auto under the one-SE rule (small
# networks here to keep the test short).
"$tactile" texture train --data "$tmp/ds" -o "$tmp/model_default_val" --hidden 8 --cnn-channels 8 \
  --epochs 5 --batch 8 -q >/dev/null
grep -q '"rule": "one-se"' "$tmp/model_default_val/selection.json"

# --model spectral and cnn: the same folder layout, eval and classify; no streaming.
"$tactile" texture train --model spectral --data "$tmp/ds" -o "$tmp/model_s" --window 40 --stride 10 -q >/dev/null
grep -q '"kind": "tactile-texture-spectral"' "$tmp/model_s/model.json"
"$tactile" texture eval --model "$tmp/model_s" --data "$tmp/ds" --split train --json "$tmp/eval_s.json" >/dev/null
grep -q '"accuracy": 1.0' "$tmp/eval_s.json"
grep -q '"windows": 54' "$tmp/eval_s.json"  # 6 x ((120 - 40) / 10 + 1), the stored stride
"$tactile" texture classify --model "$tmp/model_s" --recording "$tmp/ds/low_1.csv" --format series-csv \
  -o "$tmp/windows_s.csv" 2>/dev/null
[ "$(tail -n +2 "$tmp/windows_s.csv" | cut -d, -f4 | sort -u)" = low ]
expect_error "streams through an LSTM" "$tmp/stream_s.csv" texture classify --model "$tmp/model_s" \
  --stdin <"$tmp/ds/low_1.csv"
"$tactile" texture train --model cnn --data "$tmp/ds" -o "$tmp/model_cnn" --window 40 --stride 10 \
  --cnn-channels 8 --epochs 40 --patience 40 --lr 0.01 --batch 8 --augment 1 -q >/dev/null
grep -q '"type": "cnn"' "$tmp/model_cnn/model.json"
"$tactile" texture eval --model "$tmp/model_cnn" --data "$tmp/ds" --split train --json "$tmp/eval_cnn.json" >/dev/null
grep -q '"accuracy": 1.0' "$tmp/eval_cnn.json" || { cat "$tmp/eval_cnn.json"; exit 1; }
expect_error "odd" "$tmp/model_k" texture train --model cnn --data "$tmp/ds" -o "$tmp/model_k" --kernel 4 \
  --window 40 -q

# --model auto: every candidate's validation score in selection.json, the kept one's
# windowing in preprocess.json. 120-frame recordings leave the 64-frame spans only.
"$tactile" texture train --model auto --data "$tmp/ds" -o "$tmp/model_auto" --hidden 8 --cnn-channels 8 --epochs 5 \
  --batch 8 -q >"$tmp/auto.txt"
python3 - "$tmp/model_auto" <<'PY'
import json, sys
sel = json.load(open(sys.argv[1] + "/selection.json"))
pre = json.load(open(sys.argv[1] + "/preprocess.json"))
c = sel["candidates"]
kinds = {x["model"] for x in c}
assert kinds == {"spectral", "cnn", "lstm"}, kinds
assert all(x["val_accuracy"] is not None for x in c)
# The one-standard-error rule, recomputed here: the standard error of the best one's
# top-1 over its non-overlapping windows, Laplace-smoothed; the fewest parameters within.
assert sel["rule"] == "one-se", sel["rule"]
top = max(c, key=lambda x: x["val_accuracy"])
n = max(1.0, top["windows"]["val"] * min(1.0, top["stride"] / top["window"]))
p = (top["val_accuracy"] * n + 1) / (n + 2)
se = (p * (1 - p) / n) ** 0.5
assert abs(top["val_standard_error"] - se) < 1e-9, (top, se)
band = [x for x in c if x["val_accuracy"] >= top["val_accuracy"] - se - 1e-12]
kept = c[sel["kept"]]
assert kept in band and kept["parameters"] == min(x["parameters"] for x in band), (kept, se)
assert all(x["parameters"] > 0 for x in c)
assert pre["window"] == kept["window"] and pre["stride"] == kept["stride"], (pre, kept)
assert pre["decimation"] == kept["decimation"] and pre["normalization"] == kept["normalization"]
PY
"$tactile" texture eval --model "$tmp/model_auto" --data "$tmp/ds" --split val >/dev/null
# --selection loss: the first round's rule, the best validation top-1 (ties: lower loss).
"$tactile" texture train --model auto --selection loss --data "$tmp/ds" -o "$tmp/model_auto_loss" \
  --hidden 8 --cnn-channels 8 --epochs 5 --batch 8 -q >/dev/null
python3 - "$tmp/model_auto_loss/selection.json" <<'PY'
import json, sys
sel = json.load(open(sys.argv[1]))
c = sel["candidates"]
best = max(x["val_accuracy"] for x in c)
kept = c[sel["kept"]]
assert sel["rule"] == "loss" and kept["val_accuracy"] == best, (kept, best)
assert kept["val_loss"] == min(x["val_loss"] for x in c if x["val_accuracy"] == best)
PY
expect_error "selection" "$tmp/model_cnn_rule" texture train --model cnn --selection loss \
  --data "$tmp/ds" -o "$tmp/model_cnn_rule" -q
set +e
"$tactile" texture train --model auto --selection best --data "$tmp/ds" -o "$tmp/model_bad_rule" \
  -q >/dev/null 2>"$tmp/stderr"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--selection" "$tmp/stderr" && [ ! -e "$tmp/model_bad_rule" ] ||
  { echo "--selection best: rc $rc"; cat "$tmp/stderr"; exit 1; }
# A folder written before windows were stored (no window / stride keys): eval still works,
# at a quarter of the window length.
python3 - "$tmp/model_d2/preprocess.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
for k in ("window", "stride", "normalization"):
    p.pop(k)
json.dump(p, open(sys.argv[1], "w"))
PY
"$tactile" texture eval --model "$tmp/model_d2" --data "$tmp/ds" --split train --json "$tmp/eval_old.json" >/dev/null
grep -q '"stride": 5' "$tmp/eval_old.json"  # 20 / 4

# --split-within: contiguous train / val / test blocks per recording, a gap between them.
"$tactile" texture import --columns 't=ms*0.001,*' --label-from '^(low|high)_' \
  --split-within time:0.6,0.2,0.2,gap=10 "$tmp"/raw/low_1.csv "$tmp"/raw/high_1.csv -o "$tmp/ds_w" >/dev/null
python3 - "$tmp/ds_w/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
r = {(x["tags"]["source"], x["split"]): x for x in m["recordings"]}
assert len(r) == 6, r.keys()
low = lambda s: r[("low_1.csv", s)]
assert low("train")["tags"]["frames"] == "0-59", low("train")
assert low("val")["tags"]["frames"] == "70-89", low("val")
assert low("test")["tags"]["frames"] == "100-119", low("test")
assert low("val")["file"] == "low_1.val.csv" and low("val")["execution"] == "low_1.csv#val"
PY
[ "$(wc -l <"$tmp/ds_w/low_1.val.csv")" -eq 21 ]  # header + 20 frames
expect_error "not both" "$tmp/ds_w2" texture import --columns 't=ms*0.001,*' --label-from '^(low|high)_' \
  --split-within time:0.6,0.2,0.2 --val-fraction 0.25 "$tmp"/raw/low_1.csv -o "$tmp/ds_w2"
expect_error "sum to 1" "$tmp/ds_w3" texture import --columns 't=ms*0.001,*' --split-within time:0.6,0.2,0.3 \
  "$tmp"/raw/low_1.csv -o "$tmp/ds_w3"
expect_error "too few" "$tmp/ds_w4" texture import --columns 't=ms*0.001,*' --split-within time:0.6,0.2,0.2 \
  "$tmp"/raw/short_low.csv -o "$tmp/ds_w4"
expect_error "no column 'c'" "$tmp/ds_bad" texture import --columns 't=ms,c' "$tmp/raw/low_1.csv" -o "$tmp/ds_bad"
echo "texture CLI: ok"
