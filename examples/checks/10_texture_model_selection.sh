#!/usr/bin/env bash
# example.10_texture_model_selection: on a generated two-class data set (a 3 Hz and an
# 11 Hz sine under uniform noise of 4x their amplitude on two channels, 4 recordings a class, 2 of them validation), the
# candidate kept must be, recomputed here from the printed scores, the one with the fewest
# parameters within one standard error of the best validation top-1; the loss rule's, the
# best top-1 with the lowest loss among the tied. Needs `tactile` to import the data.
set -euo pipefail
example=$1 tactile=$2
[ "$tactile" != none ] || { echo "skipped: no tactile command to import the data set"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

mkdir -p "$tmp/raw"
for i in 1 2 3 4; do
  for class in low:3 high:11; do
    awk -v hz="${class#*:}" -v seed="$i${#class}" 'BEGIN { srand(seed); print "ms,a,b";
      for (k = 0; k < 240; k++) { t = k / 100.0;
        printf "%d,%.6f,%.6f\n", 10 * k, sin(6.2831853 * hz * t) + 4 * (rand() - 0.5),
          cos(6.2831853 * hz * t) + 4 * (rand() - 0.5) }}' >"$tmp/raw/${class%:*}_$i.csv"
  done
done
"$tactile" texture import --columns 't=ms*0.001,*' --label-from '^(low|high)_' --val-fraction 0.5 \
  --seed 1 "$tmp"/raw/*.csv -o "$tmp/ds" >/dev/null

"$example" "$tmp/ds" | tee "$tmp/out"
/usr/bin/python3 - "$tmp/out" <<'PY'
import re, sys
rows, kept = [], {}
for line in open(sys.argv[1]):
    m = re.match(r"candidate (\d+): val ([\d.]+) se ([\d.]+) loss ([\d.]+) parameters (\d+)", line)
    if m:
        rows.append(dict(val=float(m[2]), se=float(m[3]), loss=float(m[4]), params=int(m[5])))
    m = re.match(r"kept \((one-se|loss)\): (\d+)", line)
    if m:
        kept[m[1]] = int(m[2])
assert len(rows) == 4, rows  # 2 kinds x 2 windows
best = max(r["val"] for r in rows)
top = min((r for r in rows if r["val"] == best), key=lambda r: r["loss"])
assert rows[kept["loss"]] is top, (kept, rows)
band = [r for r in rows if r["val"] >= best - top["se"] - 5e-5]  # printed to 4 decimals
fewest = min(r["params"] for r in band)
assert rows[kept["one-se"]]["params"] == fewest, (kept, rows)
# On these data the CNN scores best and a spectral model is within one standard error: the
# rules must then differ (else this check could not tell them apart).
assert kept["one-se"] != kept["loss"], kept
print("ok: one-se kept", kept["one-se"], "loss kept", kept["loss"])
PY

set +e
"$example" "$tmp/missing" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok"
