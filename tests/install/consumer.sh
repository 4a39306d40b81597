#!/usr/bin/env bash
# Installs the build into a fresh prefix and builds examples/consumer against it, as a user's
# own project would (find_package(tactile CONFIG REQUIRED COMPONENTS geom eval)); runs the
# program and the installed `tactile`, and checks that no path of the build or source tree
# leaked into the installed CMake package.
#   consumer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

for component in core dev cad; do
  cmake --install "$build" --prefix "$prefix" --component "$component" >/dev/null
done
config=$(find "$prefix" -name tactileConfig.cmake)
[ -n "$config" ] || { echo "FAIL: no tactileConfig.cmake under $prefix"; exit 1; }
if grep -rlF -e "$build" -e "$source" "$(dirname "$config")"; then
  echo "FAIL: the installed CMake package names the build or source tree (files above)"
  exit 1
fi

cmake -S "$source/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; echo "FAIL: the consumer does not configure"; exit 1; }
cmake --build "$work/consumer" >"$work/build.log" 2>&1 ||
  { cat "$work/build.log"; echo "FAIL: the consumer does not build"; exit 1; }



"$prefix/bin/tactile" make-surface 3 -o "$work/s3.stl"
out=$("$work/consumer/c2m_of_mesh" "$work/s3.stl" "$work/s3.stl")
echo "consumer: $out"
[[ "$out" =~ ^c2m\ mean\ 0\.000000\ std\ 0\.000000\ mm ]] ||
  { echo "FAIL: a mesh against itself must give 0 (got: $out)"; exit 1; }

# The installed program finds its optional parts in PREFIX/LIBDIR/tactile.
step=()
[ -f "$build/lib/tactile/libtactile_part_cad.so" ] && step=(--step "$work/r3.stp")
"$prefix/bin/tactile" reconstruct --contacts "$source/testdata/contacts/surface3.csv" \
  -o "$work/r3.stl" "${step[@]}"
if [ ${#step[@]} -gt 0 ] && [ ! -s "$work/r3.stp" ]; then
  echo "FAIL: no STEP from the installed tactile (the CAD part was not found)"
  exit 1
fi
out=$("$work/consumer/c2m_of_mesh" "$work/s3.stl" "$work/r3.stl")
echo "consumer: $out"
echo "PASS"
