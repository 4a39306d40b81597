#!/usr/bin/env bash
# Start-up of the `tactile` executables beside CloudCompare's command line, in one run
# (doc/benchmarks.md, "Start-up"). For each command: median wall time of RUNS runs, the
# shared libraries it needs (ldd) and those it maps (LD_DEBUG=files: dlopen'ed modules
# included), and whether a heavy library is mapped by `tactile eval` on PLY/STL/XYZ input.
#   apps/bench/startup.sh [BUILD_DIR] [RUNS]
set -euo pipefail
build=${1:-build}
runs=${2:-10}
tactile=$build/bin/tactile
[ -x "$tactile" ] || { echo "startup.sh: $tactile not built" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median_ms() {  # median wall time of "$@" over $runs runs, in ms
  local t=()
  for _ in $(seq "$runs"); do
    local s e
    s=$(date +%s%N)
    "$@" >/dev/null 2>&1 || true
    e=$(date +%s%N)
    t+=($(((e - s) / 1000)))
  done
  printf '%s\n' "${t[@]}" | sort -n | awk '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%.1f", m/1000}'
}
mapped() {  # number of shared objects a command maps, dlopen included
  LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -c 'calling init:' || true
}
heavy='pcl|vtk|opencv|gdal|torch|c10|ros|TK[A-Z]|ceres|freenect'

"$tactile" make-surface 3 -o "$work/s3.stl" >/dev/null
"$tactile" reconstruct --contacts "$(dirname "$0")/../../testdata/contacts/surface3.csv" \
  -o "$work/r3.stl" >/dev/null
"$tactile" eval --reference "$work/s3.stl" --compared "$work/r3.stl" --ply "$work/r3.ply" \
  >/dev/null

printf '| command | median wall (ms, %s runs) | ldd libraries | mapped shared objects | heavy libraries mapped |\n' "$runs"
printf '| --- | --- | --- | --- | --- |\n'
row() {
  local label=$1
  shift
  local ms libs maps heavy_list
  ms=$(median_ms "$@")
  libs=$(ldd "$1" | wc -l)
  maps=$(mapped "$@")
  heavy_list=$(LD_DEBUG=files "$@" 2>&1 >/dev/null | grep 'calling init:' |
    sed 's/.*calling init: //' | grep -E "$heavy" | xargs -r -n1 basename | tr '\n' ' ' || true)
  printf '| `%s` | %s | %s | %s | %s |\n' "$label" "$ms" "$libs" "$maps" "${heavy_list:-none}"
}
row "tactile --help" "$tactile" --help
row "tactile eval --help" "$tactile" eval --help
row "tactile eval (STL vs PLY cloud)" "$tactile" eval --reference "$work/s3.stl" \
  --compared "$work/r3.ply" --json "$work/e.json"
row "tactile eval (STL vs STL, --align auto)" "$tactile" eval --reference "$work/s3.stl" \
  --compared "$work/r3.stl" --align auto --json "$work/e2.json"
if [ -x "$build/bin/tactile-ml" ]; then
  row "tactile-ml --help" "$build/bin/tactile-ml" --help
fi
if command -v CloudCompare >/dev/null; then
  export QT_QPA_PLATFORM=offscreen
  ms=$(median_ms CloudCompare -SILENT -O "$work/r3.ply")
  libs=$(ldd "$(command -v CloudCompare)" | wc -l)
  printf '| `CloudCompare -SILENT -O cloud.ply` | %s | %s | | |\n' "$ms" "$libs"
else
  echo "(CloudCompare not installed: no reference row)"
fi
