#!/usr/bin/env bash
# End-to-end test of `tactile make-surface` (doc/surfaces.md).
# Usage: make_surface.sh PATH_TO_TACTILE TESTDATA_DIR
set -euo pipefail

tactile="$1"
testdata="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Runs the command, expects exit code $1, keeps stderr in $work/stderr.
expect_exit() {
  local expected="$1"
  shift
  local code=0
  "$@" 2>"$work/stderr" >"$work/stdout" || code=$?
  [[ "$code" == "$expected" ]] || fail "'$*' exited $code, expected $expected: $(cat "$work/stderr")"
}

# --list: the 13 names, one per line, with their dimensions.
expect_exit 0 "$tactile" make-surface --list
[[ "$(wc -l <"$work/stdout")" == 13 ]] || fail "--list printed $(wc -l <"$work/stdout") lines"
grep -q '^5 .*200 x 160 mm' "$work/stdout" || fail "--list lacks the size of surface 5"

# Surfaces 1-5 at 2 mm and their 20 mm contact grids are the committed files, byte for byte.
for n in 1 2 3 4 5; do
  expect_exit 0 "$tactile" make-surface "$n" -o "$work/s$n.stl" --resolution 2 \
    --contacts "$work/s$n.csv" --spacing 20
  cmp "$work/s$n.stl" "$testdata/surfaces/surface$n.stl" || fail "surface $n STL differs"
  cmp "$work/s$n.csv" "$testdata/contacts/surface$n.csv" || fail "surface $n contacts differ"
done
[[ "$(wc -l <"$work/s5.csv")" == 100 ]] || fail "surface 5 should have 99 contacts"

# The fixtures' names are accepted too: surface3 is 3, byte for byte.
expect_exit 0 "$tactile" make-surface surface3 -o "$work/f3.stl" --resolution 2 \
  --contacts "$work/f3.csv" --spacing 20
cmp "$work/f3.stl" "$testdata/surfaces/surface3.stl" || fail "surface3 differs from 3"
cmp "$work/f3.csv" "$testdata/contacts/surface3.csv" || fail "surface3's contacts differ"
expect_exit 0 "$tactile" make-surface surface3a -o "$work/f3a.stl" --resolution 3
expect_exit 0 "$tactile" make-surface 3a -o "$work/g3a.stl" --resolution 3
cmp "$work/f3a.stl" "$work/g3a.stl" || fail "surface3a differs from 3a"

# Every surface, twice: same bytes; binary STL size is 84 + 50 * triangles.
for name in mug shampoo comb aerosol 3a 3d; do
  expect_exit 0 "$tactile" make-surface "$name" -o "$work/a.stl" --resolution 3
  expect_exit 0 "$tactile" make-surface "$name" -o "$work/b.stl" --resolution 3
  cmp "$work/a.stl" "$work/b.stl" || fail "$name is not deterministic"
  size=$(stat -c %s "$work/a.stl")
  count=$(od -An -tu4 -j80 -N4 "$work/a.stl" | tr -d ' ')
  [[ "$size" == $((84 + 50 * count)) ]] || fail "$name: $size bytes for $count triangles"
  head -c 80 "$work/a.stl" | tr -d '\0' | grep -qx "tactile make-surface $name" ||
    fail "$name: wrong STL header"
done

# Bad input: exit 2, one line on stderr, no file written (not even a temporary one).
rm -rf "$work/out" && mkdir "$work/out"
expect_exit 2 "$tactile" make-surface sphere -o "$work/out/x.stl"
[[ "$(cat "$work/stderr")" == "tactile: make-surface: unknown surface 'sphere' (valid: 1, 2, 3, 4, 5, mug, shampoo, comb, aerosol, 3a, 3b, 3c, 3d)" ]] ||
  fail "unexpected message: $(cat "$work/stderr")"
expect_exit 2 "$tactile" make-surface mug -o "$work/out/x.stl" --contacts "$work/out/x.csv"
expect_exit 2 "$tactile" make-surface 1 -o "$work/out/x.stl" --resolution 0
expect_exit 2 "$tactile" make-surface 5 -o "$work/out/x.stl" --resolution 0.01
expect_exit 2 "$tactile" make-surface 1 -o "$work/out/x.stl" --contacts "$work/out/x.csv" --spacing 100
expect_exit 2 "$tactile" make-surface 1 -o "$work/out/x.stl" --spacing 20
expect_exit 2 "$tactile" make-surface 1
[[ "$(wc -l <"$work/stderr")" == 1 ]] || fail "a missing -o should give one line on stderr"
[[ -z "$(ls -A "$work/out")" ]] || fail "bad input left files: $(ls -A "$work/out")"

echo "make_surface.sh: all checks passed"
