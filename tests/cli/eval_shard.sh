#!/usr/bin/env bash
# End-to-end: `tactile eval --manifest --shard K/N` and `tactile eval merge` give the serial
# run's table byte for byte and its per-pair JSON (timings aside); the CloudCompare 2.13
# options and the distribution fits on the command line; the bad-input paths.
set -euo pipefail
tactile=$1
data=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
source "$(dirname "$0")/lib/expect_error.bash"

s=$data/surfaces
{
  echo '{"pairs": ['
  first=1
  for i in 1 2 3 4 5 6 7; do
    r=$(( (i - 1) % 5 + 1 )) c=$(( i % 5 + 1 ))
    [ $first -eq 1 ] || echo ','
    first=0
    printf '{"name": "pair %d", "reference": "%s/surface%d.stl", "compared": "%s/surface%d.stl"}' \
      "$i" "$s" "$r" "$s" "$c"
  done
  echo '], "layout": "full", "first_column": "Pairs"}'
} >"$tmp/m.json"
opts=(--sample 1500 --reference-sample 3000 --metrics c2m,c2c --fit -q)

"$tactile" eval --manifest "$tmp/m.json" "${opts[@]}" --json "$tmp/serial.json" \
  --table "$tmp/serial.md" >/dev/null
for k in 1 2 3; do
  "$tactile" eval --manifest "$tmp/m.json" --shard "$k/3" "${opts[@]}" --json "$tmp/part$k.json" \
    >/dev/null
done
# Any order of the parts.
"$tactile" eval merge "$tmp/part3.json" "$tmp/part1.json" "$tmp/part2.json" \
  --json "$tmp/all.json" --table "$tmp/all.md" >"$tmp/stdout"
cmp "$tmp/serial.md" "$tmp/all.md"
cmp "$tmp/serial.md" "$tmp/stdout"
grep -q "Gauss μ" "$tmp/all.md"
[ "$(grep -c "^| pair" "$tmp/all.md")" -eq 49 ]  # 7 thesis rows, 7 x 6 fit rows
if [ -x "$py" ]; then
  "$py" - "$tmp/serial.json" "$tmp/all.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
strip = lambda j: [{k: v for k, v in p.items() if k != "timings_s"} for p in j["pairs"]]
assert strip(a) == strip(b), "merged JSON differs from the serial run"
assert [p["index"] for p in b["pairs"]] == list(range(7))
PY
fi

# Bad shards and merges.
expect_error "'4/3' is not K/N" "$tmp/x.json" eval --manifest "$tmp/m.json" --shard 4/3 --json "$tmp/x.json" -q
expect_error "needs --manifest" "$tmp/x.json" eval --reference "$s/surface1.stl" --compared "$s/surface2.stl" --shard 1/2 --json "$tmp/x.json" -q
expect_error "shard 2/3 is missing" "$tmp/x.json" eval merge "$tmp/part1.json" "$tmp/part3.json" --json "$tmp/x.json"
expect_error "given twice" "$tmp/x.md" eval merge "$tmp/part1.json" "$tmp/part1.json" "$tmp/part2.json" "$tmp/part3.json" --table "$tmp/x.md"
expect_error "not a shard output" "$tmp/x.md" eval merge "$tmp/serial.json" --table "$tmp/x.md"

# CloudCompare 2.13 options, a local model and the fits with their histogram.
"$tactile" eval --reference "$s/surface1.stl" --compared "$s/surface1.stl" --compared-vertices \
  --reference-sample 20000 --metrics c2m,c2c --unsigned --split xy_z --c2c-model ls \
  --c2c-neighbours 6 --max-distance 5 --max-distance-mode clamp --histogram "$tmp/h.png" \
  --json "$tmp/o.json" -q >/dev/null
[ "$(head -c 4 "$tmp/h.png" | od -An -c | tr -d ' ')" = "211PNG" ]
if [ -x "$py" ]; then
  "$py" - "$tmp/o.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
m = j["metrics"]
assert "c2m_signed" not in m and "c2c_xy" in m and "c2c_x" not in m, sorted(m)
assert m["c2m"]["max"] < 1e-9, m["c2m"]          # its own vertices lie on the mesh
assert "gaussian" in j["fits"]["c2c"] and "weibull" in j["fits"]["c2c"]
PY
fi
# (A CLI11 usage error: its own two-line message.)
if "$tactile" eval --reference "$s/surface1.stl" --compared "$s/surface2.stl" --c2c-model ls \
  --c2c-neighbours 6 --c2c-radius 1 2>"$tmp/stderr" >/dev/null; then
  echo "--c2c-neighbours with --c2c-radius was accepted"; exit 1
fi
grep -q "excludes" "$tmp/stderr"
expect_error "histogram" "$tmp/x.png" eval --manifest "$tmp/m.json" --histogram "$tmp/x.png" -q
echo "eval shard/merge and options: ok"
