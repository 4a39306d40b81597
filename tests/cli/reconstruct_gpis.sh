#!/usr/bin/env bash
# End-to-end: tactile reconstruct --method gpis (mesh with a sigma field, NURBS for CAD),
# on a complete grid and on one with holes, and its bad-input paths.
set -euo pipefail
tactile=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"

"$tactile" make-surface 1 -o "$tmp/truth1.stl" --resolution 0.5 >/dev/null
"$tactile" reconstruct --contacts "$data/contacts/surface1.csv" --method gpis -o "$tmp/s1.ply" \
  --iges "$tmp/s1.igs" --step "$tmp/s1.stp" --sigma-png "$tmp/sigma.png" \
  --reference "$tmp/truth1.stl" --summary "$tmp/s1.json" >"$tmp/stdout"
grep -q "GPIS" "$tmp/stdout"
for f in s1.ply s1.igs s1.stp sigma.png s1.json; do [ -s "$tmp/$f" ] || { echo "missing $f"; exit 1; }; done
head -c 600 "$tmp/s1.ply" | grep -aq "property double scalar_sigma"
/usr/bin/python3 - "$tmp/s1.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["method"] == "gpis", s["method"]
assert s["contact_count"] == 25
assert s["deviation"]["mean"] < 0.1, s["deviation"]
assert 0 < s["sigma"]["mean"] < s["sigma"]["max"]
assert s["nurbs"]["fit_max_error_mm"] < 0.05, s["nurbs"]
assert s["gp"]["length_scale_mm"] > 0
assert s["gp"]["noise"] == "given" and s["gp"]["value_noise_mm"] == 0.05, s["gp"]
PY
# --gpis-noise fit: the two noise levels by marginal likelihood, recorded in the summary
# (the exact contacts' noise is fitted below the given levels).
"$tactile" reconstruct --contacts "$data/contacts/surface1.csv" --method gpis -o "$tmp/fit.stl" \
  --gpis-noise fit --summary "$tmp/fit.json" >/dev/null
/usr/bin/python3 - "$tmp/fit.json" <<'PY'
import json, sys
gp = json.load(open(sys.argv[1]))["gp"]
assert gp["noise"] == "fit", gp
assert gp["value_noise_mm"] < 0.05 and gp["value_noise_mm"] >= 0.005, gp
PY
# The CAD file reads back as one B-spline surface: the STEP round trip is checked by cad_export.

# A grid with holes (contacts 5 and 6 missing) is refused by hermite, fine for gpis.
head -n 5 "$data/contacts/surface1.csv" >"$tmp/holes.csv"
sed -n '8,30p' "$data/contacts/surface1.csv" >>"$tmp/holes.csv"
"$tactile" reconstruct --contacts "$tmp/holes.csv" --method gpis -o "$tmp/holes.stl" \
  --summary "$tmp/holes.json" >/dev/null
grep -q '"contact_count": 23' "$tmp/holes.json"
# ... and hermite with --fill gpis takes its two holes from the GPIS.
"$tactile" reconstruct --contacts "$tmp/holes.csv" --fill gpis -o "$tmp/filled.stl" \
  --reference "$tmp/truth1.stl" --summary "$tmp/filled.json" >/dev/null
/usr/bin/python3 - "$tmp/filled.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["method"] == "hermite"
assert [(h["row"], h["col"]) for h in s["filled_by_gpis"]] == [(0, 4), (1, 0)], s["filled_by_gpis"]
assert s["deviation"]["mean"] < 0.1, s["deviation"]
PY

# Bad input: one line, exit 2, nothing written.
printf 'row,col,x,y,z,nx,ny,nz\n0,0,0,0,0,0,0,1\n0,1,20,0,0,0,0,1\n1,0,0,20,nan,0,0,1\n' >"$tmp/nan.csv"
expect_error "column z: 'nan' is not a finite number" "$tmp/out.stl" \
  reconstruct --contacts "$tmp/nan.csv" --method gpis -o "$tmp/out.stl"
printf 'row,col,x,y,z,nx,ny,nz\n0,0,0,0,0,0,0,1\n0,1,20,0,0,0,0,1\n' >"$tmp/two.csv"
expect_error "at least 3 contacts" "$tmp/out.stl" \
  reconstruct --contacts "$tmp/two.csv" --method gpis -o "$tmp/out.stl"
expect_error "not available with --method gpis" "$tmp/out.stl" \
  reconstruct --contacts "$data/contacts/surface1.csv" --method gpis --solid -o "$tmp/out.stl"
expect_error "must be > 0 with --gpis-noise fit" "$tmp/out.stl" reconstruct --method gpis \
  --contacts "$data/contacts/surface1.csv" --gpis-noise fit --gpis-value-noise 0 -o "$tmp/out.stl"
expect_error "unknown mesh format" "$tmp/out.xyz" \
  reconstruct --contacts "$data/contacts/surface1.csv" --method gpis -o "$tmp/out.xyz"
expect_error "cannot create output file" "$tmp/out.stl" reconstruct --method gpis \
  --contacts "$data/contacts/surface1.csv" -o "$tmp/out.stl" --iges /nonexistent/dir/x.igs
echo "reconstruct --method gpis CLI: all checks passed"
