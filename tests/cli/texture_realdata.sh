#!/usr/bin/env bash
# Real data (issue 16): on fabricslide's board task (pitch 2 mm vs 10 mm, leave-one-speed-
# out: train F120 + F150 of three speeds, validation F135 of them, test the fourth), the
# classifier of `tactile texture train` with its defaults (since the second round
# `--model auto` under the one-standard-error rule, about 100 s a fold), scored by `texture
# eval` with its defaults, must be within 2 points of an independent spectral baseline or
# above it (mean over the four folds). The baseline is written here in numpy, not with libclassify: log
# band powers (8 log-spaced bands of a Hann-windowed FFT, DC left out) + window mean and log
# std per channel, standardised, L2-regularised softmax regression fitted on the training
# windows, on the windows the default model was trained on (read from its preprocess.json:
# matched windows). Skips (exit 77) where the shared data are absent.
set -euo pipefail
tactile=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/lib/skip.bash"
require_python "compute the numpy baseline"
/usr/bin/python3 -c 'import numpy' 2>/dev/null || skip "python3-numpy is needed for the baseline"
# TACTILE_SHARED_DATA (a data folder) replaces the two usual places when set.
board=""
places=("$here/../../../shared/data" /work/shared/data)
[ -z "${TACTILE_SHARED_DATA:-}" ] || places=("$TACTILE_SHARED_DATA")
for p in "${places[@]}"; do
  d="$p/tactile/fabricslide/board"
  if [ -d "$d" ]; then board=$d; break; fi
done
[ -n "$board" ] || skip "no fabricslide data (../shared/data or /work/shared/data): real-data test not run"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$tactile" texture import "$board"/Board*.csv --columns 't=timestamp*0.001,*' \
  --label-from '^Board(\d+mm)_' --tag 'speed=_V-(\d+)mmps' --tag 'force=_(F\d+)_' -o "$tmp/all" >/dev/null

for speed in 5 10 20 30; do
  fold="$tmp/fold$speed"
  mkdir -p "$fold"
  cp "$tmp"/all/*.csv "$fold/"
  /usr/bin/python3 - "$tmp/all/manifest.json" "$fold/manifest.json" "$speed" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for r in m["recordings"]:
    t = r["tags"]
    r["split"] = "test" if t["speed"] == sys.argv[3] else ("val" if t["force"] == "F135" else "train")
json.dump(m, open(sys.argv[2], "w"), indent=1)
PY
  "$tactile" texture train --data "$fold" -o "$fold/model" -q >"$fold/train.txt"
  "$tactile" texture eval --model "$fold/model" --data "$fold" --split test --json "$fold/eval.json" >/dev/null
done

/usr/bin/python3 - "$tmp" <<'PY'
import csv, json, sys
import numpy as np

tmp = sys.argv[1]

def windows(path, pre):
    rows = list(csv.reader(open(path)))
    x = np.array(rows[1:], dtype=float)[:, 1:]  # drop t
    d = pre["decimation"]
    x = x[: len(x) // d * d].reshape(-1, d, x.shape[1]).mean(1)
    w, s = pre["window"], pre["stride"]
    out = [x[i:i + w] for i in range(0, len(x) - w + 1, s)]
    if pre.get("center"):
        out = [o - o.mean(0) for o in out]
    return out

def features(win, bands=8):
    n = win.shape[0]
    c = win - win.mean(0)
    hann = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)
    p = np.abs(np.fft.rfft(c * hann[:, None], axis=0)) ** 2
    last = n // 2
    edges = np.unique(np.round(np.exp(np.log(last + 1.0) * np.arange(bands + 1) / bands)).astype(int))
    edges[0] = 1
    edges[-1] = last + 1
    f = [np.log(1e-12 + p[edges[b]:max(edges[b + 1], edges[b] + 1)].mean(0)) for b in range(len(edges) - 1)]
    f.append(win.mean(0))
    f.append(np.log(1e-12 + c.std(0)))
    return np.concatenate(f)

def fit(x, y, k, l2=1e-2, steps=500, lr=0.5):
    mu, sd = x.mean(0), x.std(0)
    sd[sd < 1e-12] = 1
    z = (x - mu) / sd
    w = np.zeros((z.shape[1], k)); b = np.zeros(k)
    t = np.eye(k)[y]
    for _ in range(steps):
        a = z @ w + b
        a -= a.max(1, keepdims=True)
        p = np.exp(a); p /= p.sum(1, keepdims=True)
        g = (p - t) / len(z)
        w -= lr * (z.T @ g + l2 * w); b -= lr * g.sum(0)
    return lambda q: (((q - mu) / sd) @ w + b).argmax(1)

default, baseline = [], []
for speed in ["5", "10", "20", "30"]:
    fold = f"{tmp}/fold{speed}"
    m = json.load(open(f"{fold}/manifest.json"))
    pre = json.load(open(f"{fold}/model/preprocess.json"))
    classes = m["classes"]
    xs = {"train": [], "test": []}; ys = {"train": [], "test": []}
    for r in m["recordings"]:
        if r["split"] not in xs:
            continue
        for win in windows(f"{fold}/{r['file']}", pre):
            xs[r["split"]].append(features(win)); ys[r["split"]].append(classes.index(r["label"]))
    predict = fit(np.array(xs["train"]), np.array(ys["train"]), len(classes))
    acc = float((predict(np.array(xs["test"])) == np.array(ys["test"])).mean())
    ev = json.load(open(f"{fold}/eval.json"))
    default.append(ev["accuracy"]); baseline.append(acc)
    print(f"test speed {speed} mm/s: default {ev['accuracy']:.3f} ({ev['kind']}, window "
          f"{ev['window']}, stride {ev['stride']}, {ev['windows']} windows), numpy baseline {acc:.3f}")
d, b = np.mean(default), np.mean(baseline)
print(f"mean: default {d:.3f}, numpy spectral baseline {b:.3f}")
if d < b - 0.02:
    sys.exit(f"the default classifier ({d:.3f}) is more than 2 points below the spectral baseline ({b:.3f})")
PY
echo "texture real data: ok"
