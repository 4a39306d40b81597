#!/usr/bin/env bash
# End-to-end: tactile eval on reconstructions of the thesis surfaces, batch mode, automatic
# alignment of a moved reconstruction, and the bad-input paths.
set -euo pipefail
tactile=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "check the reports"

expect_error() {  # expect_error PATTERN ARGS...: exit 2, one line naming the problem, no outputs
  local pattern=$1
  shift
  set +e
  "$tactile" "$@" -q 2>"$tmp/stderr" >/dev/null
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc for: $*"; cat "$tmp/stderr"; exit 1; }
  [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || { echo "expected one line:"; cat "$tmp/stderr"; exit 1; }
  grep -q -- "$pattern" "$tmp/stderr" || { echo "stderr lacks '$pattern':"; cat "$tmp/stderr"; exit 1; }
  [ ! -e "$tmp/out.json" ] || { echo "partial output left behind"; exit 1; }
}

truth=$data/surfaces/surface3.stl
"$tactile" reconstruct --contacts "$data/contacts/surface3.csv" -o "$tmp/rec3.stl" >/dev/null

# One pair, every output.
"$tactile" eval --reference "$truth" --compared "$tmp/rec3.stl" --sample 20000 \
  --reference-sample 40000 --json "$tmp/e.json" --ply "$tmp/e.ply" --png "$tmp/e.png" \
  --table "$tmp/t.md" --name 3 -q >"$tmp/stdout"
for f in e.json e.ply e.png t.md; do [ -s "$tmp/$f" ] || { echo "missing $f"; exit 1; }; done
grep -q '^| 3 | ' "$tmp/t.md"
head -c 8 "$tmp/e.png" | od -An -c | grep -q 'P   N   G'
grep -q 'property double scalar_c2m_signed' "$tmp/e.ply"
if [ -x "$py" ]; then
  "$py" - "$tmp/e.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"):
    s = j["metrics"][k]
    assert set(("count", "mean", "std", "rms", "min", "max", "p50", "p95", "p99")) <= set(s), k
    assert s["count"] == 20000, (k, s["count"])
assert 0 < j["metrics"]["c2m"]["mean"] < 0.2, j["metrics"]["c2m"]
h = j["metrics"]["hausdorff"]
assert h["symmetric"] == max(h["ref_to_cmp"], h["cmp_to_ref"])
assert len(j["alignment"]["matrix"]) == 4 and j["alignment"]["method"] == "none"
assert "thesis_octree" in j
PY
fi

# Same seed, same numbers.
"$tactile" eval --reference "$truth" --compared "$tmp/rec3.stl" --sample 20000 \
  --reference-sample 40000 --table "$tmp/t2.md" --name 3 -q >/dev/null
cmp "$tmp/t.md" "$tmp/t2.md"

# A reconstruction moved by 40 mm in x and 5 mm in z is found again by --align auto.
awk -F, 'NR == 1 { print; next } { $3 += 40; $5 += 5; print }' OFS=, \
  "$data/contacts/surface3.csv" >"$tmp/moved.csv"
"$tactile" reconstruct --contacts "$tmp/moved.csv" -o "$tmp/moved.stl" >/dev/null
"$tactile" eval --reference "$tmp/rec3.stl" --compared "$tmp/moved.stl" --sample 5000 \
  --reference-sample 20000 --align auto --metrics c2m --json "$tmp/a.json" -q >/dev/null
if [ -x "$py" ]; then
  "$py" - "$tmp/a.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
m = j["alignment"]["matrix"]
assert abs(m[0][3] + 40) < 0.05 and abs(m[2][3] + 5) < 0.05, m
assert j["metrics"]["c2m"]["mean"] < 0.02, j["metrics"]["c2m"]
PY
fi

# --align best: automatic alignment and ICP from the data's own frame, the lower ICP RMS
# kept. ICP alone cannot undo 40 mm on this surface, so best is auto here, to the bit.
"$tactile" eval --reference "$tmp/rec3.stl" --compared "$tmp/moved.stl" --sample 5000 \
  --reference-sample 20000 --align best --metrics c2m --json "$tmp/b.json" -q >/dev/null
if [ -x "$py" ]; then
  "$py" - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["alignment"]["rms_mm"] <= a["alignment"]["rms_mm"], (a["alignment"], b["alignment"])
assert b["metrics"]["c2m"]["mean"] < 0.02, b["metrics"]["c2m"]
PY
fi

# Batch mode: a manifest of two pairs gives one table with two rows.
cat >"$tmp/pairs.json" <<JSON
{"pairs": [{"name": "3", "reference": "$truth", "compared": "rec3.stl"},
           {"name": "3 again", "reference": "$truth", "compared": "rec3.stl"}]}
JSON
"$tactile" eval --manifest "$tmp/pairs.json" --sample 5000 --reference-sample 10000 \
  --table "$tmp/batch.md" -q >/dev/null
[ "$(grep -c '^| 3' "$tmp/batch.md")" -eq 2 ]

# Units: a compared cloud in metres against a reference in mm is flagged.
"$tactile" eval --reference "$truth" --compared "$tmp/rec3.stl" --scale 0.001 --sample 2000 \
  --metrics c2m -q 2>"$tmp/warn" >/dev/null
grep -q "warning: .*--scale 1000" "$tmp/warn"

# Bad input.
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1\n' >"$tmp/bad.ply"
expect_error "bad.ply: vertex 1" eval --reference "$truth" --compared "$tmp/bad.ply" --json "$tmp/out.json"
head -c 100 "$truth" >"$tmp/trunc.stl"
expect_error "trunc.stl: truncated binary STL" eval --reference "$tmp/trunc.stl" --compared "$tmp/rec3.stl" --json "$tmp/out.json"
printf '1 2 3\n4 5 nan\n' >"$tmp/nan.xyz"
expect_error "nan.xyz: point 1 has a non-finite coordinate" eval --reference "$truth" --compared "$tmp/nan.xyz" --json "$tmp/out.json"
printf 'x y z\n' >"$tmp/empty.xyz"
expect_error "empty.xyz: no points" eval --reference "$truth" --compared "$tmp/empty.xyz" --json "$tmp/out.json"
printf '0,0,0,0,0,0\n1,0,0,1,0,0\n' >"$tmp/two.csv"
expect_error "two.csv" eval --reference "$truth" --compared "$tmp/rec3.stl" --align "pairs:$tmp/two.csv" --json "$tmp/out.json"
expect_error "--align: unknown alignment method 'bogus' (valid: none, pairs, icp, auto, best, placement)" eval --reference "$truth" --compared "$tmp/rec3.stl" --align bogus --json "$tmp/out.json"
expect_error "--align: pairs needs a file" eval --reference "$truth" --compared "$tmp/rec3.stl" --align pairs --json "$tmp/out.json"
printf '{"pairs": [{"reference": 3}]}' >"$tmp/bad_manifest.json"
expect_error "bad_manifest.json: pair 1 needs a string" eval --manifest "$tmp/bad_manifest.json" --json "$tmp/out.json"
# --max-sigma: a GPIS reconstruction evaluated where its sigma field vouches for it.
"$tactile" make-surface 1 -o "$tmp/truth1.stl" --resolution 1 >/dev/null
"$tactile" reconstruct --contacts "$data/contacts/surface1.csv" --method gpis -o "$tmp/g1.ply" \
  >/dev/null
"$tactile" eval --reference "$tmp/truth1.stl" --compared "$tmp/g1.ply" --metrics c2m \
  --json "$tmp/all.json" -q >/dev/null
"$tactile" eval --reference "$tmp/truth1.stl" --compared "$tmp/g1.ply" --metrics c2m \
  --max-sigma 0.1 --json "$tmp/masked.json" -q >/dev/null
$py - "$tmp/all.json" "$tmp/masked.json" <<'PY'
import json, sys
full, masked = (json.load(open(p)) for p in sys.argv[1:])
m = masked["sigma_mask"]
assert "sigma_mask" not in full
assert m["field"] == "sigma" and m["max_sigma_mm"] == 0.1 and m["unit"] == "triangles", m
assert 0 < m["kept"] < m["total"], m                      # the bound cuts the uncertain rim
assert 0 < m["kept_area_mm2"] < m["total_area_mm2"], m
assert masked["metrics"]["c2m"]["max"] <= full["metrics"]["c2m"]["max"], (masked, full)
PY
expect_error "truth1.stl: no per-vertex field 'sigma' for --max-sigma (of the mesh formats, only PLY" \
  eval --reference "$tmp/g1.ply" --compared "$tmp/truth1.stl" --max-sigma 0.1 --json "$tmp/out.json"
expect_error "g1.ply: no triangle has sigma <= 0.001 mm" \
  eval --reference "$tmp/truth1.stl" --compared "$tmp/g1.ply" --max-sigma 0.001 --json "$tmp/out.json"
for bad in nan -1; do
  expect_error "--max-sigma: must be a finite number >= 0 (mm)" \
    eval --reference "$tmp/truth1.stl" --compared "$tmp/g1.ply" --max-sigma "$bad" --json "$tmp/out.json"
done
printf 'x y z\n0 0 0\n1 0 0\n' >"$tmp/plain.xyz"
expect_error "plain.xyz: no per-vertex field 'sigma' for --max-sigma (fields: none)" \
  eval --reference "$tmp/truth1.stl" --compared "$tmp/plain.xyz" --max-sigma 0.1 --json "$tmp/out.json"
# --chunk: the compared cloud streamed a block at a time gives the same files as a whole
# run (e.ply, written above, is a binary PLY cloud with scalar fields to skip).
"$tactile" eval --reference "$truth" --compared "$tmp/e.ply" --metrics c2m,c2c --split xy_z \
  --reference-sample 40000 --ply "$tmp/whole.ply" --json "$tmp/whole.json" --table "$tmp/whole.md" -q >/dev/null
"$tactile" eval --reference "$truth" --compared "$tmp/e.ply" --metrics c2m,c2c --split xy_z \
  --reference-sample 40000 --chunk 3001 --ply "$tmp/chunked.ply" --json "$tmp/chunked.json" \
  --table "$tmp/chunked.md" -q >/dev/null
cmp "$tmp/whole.ply" "$tmp/chunked.ply"
cmp "$tmp/whole.md" "$tmp/chunked.md"
"$tactile" eval --reference "$truth" --compared "$tmp/e.ply" --chunk 5000 --json "$tmp/default.json" -q >/dev/null
$py - "$tmp/whole.json" "$tmp/chunked.json" "$tmp/default.json" <<'PY'
import json, sys
whole, chunked, default = (json.load(open(p)) for p in sys.argv[1:])
assert whole["metrics"] == chunked["metrics"], (whole["metrics"], chunked["metrics"])
assert chunked["inputs"] == whole["inputs"] and whole["inputs"]["compared_points"] == 20000, chunked["inputs"]
# With --chunk the default metrics are c2m and c2c (Hausdorff and octree need the whole cloud).
assert sorted(default["metrics"]) == ["c2c", "c2c_x", "c2c_y", "c2c_z", "c2m", "c2m_signed"], default["metrics"]
assert "hausdorff" not in default and "thesis_octree" not in default
PY
expect_error "--chunk: needs --align none" \
  eval --reference "$truth" --compared "$tmp/e.ply" --chunk 100 --align icp --json "$tmp/out.json"
expect_error "--chunk: computes c2m and c2c only" \
  eval --reference "$truth" --compared "$tmp/e.ply" --chunk 100 --metrics c2m,hausdorff --json "$tmp/out.json"
expect_error "--png: not with --chunk" \
  eval --reference "$truth" --compared "$tmp/e.ply" --chunk 100 --png "$tmp/out.png" --json "$tmp/out.json"
expect_error "--chunk: must be at least 1 point" \
  eval --reference "$truth" --compared "$tmp/e.ply" --chunk 0 --json "$tmp/out.json"
expect_error "rec3.stl: --chunk reads binary PLY clouds only" \
  eval --reference "$truth" --compared "$tmp/rec3.stl" --chunk 100 --json "$tmp/out.json"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n' >"$tmp/ascii.ply"
expect_error "ascii.ply: an ASCII PLY: reading in chunks needs a binary one" \
  eval --reference "$truth" --compared "$tmp/ascii.ply" --chunk 100 --json "$tmp/out.json"
# A NaN in the last block: one line naming the point, and neither the JSON nor the PLY
# (whose first blocks were already written) is left behind.
$py - "$tmp/nan.ply" <<'PY'
import struct, sys
rows = [(float(i), 1.0, 2.0) for i in range(10)] + [(float("nan"), 0.0, 0.0)]
with open(sys.argv[1], "wb") as f:
    f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(rows))
    f.write(b"property float x\nproperty float y\nproperty float z\nend_header\n")
    for r in rows:
        f.write(struct.pack("<3f", *r))
PY
mkdir "$tmp/partial"
expect_error "nan.ply: point 10 has a non-finite coordinate" \
  eval --reference "$truth" --compared "$tmp/nan.ply" --chunk 4 --ply "$tmp/partial/out.ply" --json "$tmp/out.json"
[ -z "$(ls -A "$tmp/partial")" ] || { echo "--chunk left files behind:"; ls -la "$tmp/partial"; exit 1; }
echo "eval CLI: all checks passed"
