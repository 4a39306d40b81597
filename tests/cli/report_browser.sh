#!/usr/bin/env bash
# Browser test of report.html: headless Chromium opens the report of a tiny pipeline run
# from disk without network, the page logs no error, its 3D canvas has drawn pixels (the
# page logs their share), and a screenshot of the first 3D view shows the coloured
# reconstruction. The screenshot is kept as build/report_screenshot.png (CI artifact).
set -euo pipefail
tactile=$1
chromium=${CHROMIUM:-/usr/bin/chromium}
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
[ -x "$chromium" ] || skip "$chromium is not installed (Debian package chromium)"
py=/usr/bin/python3
require_python "read the screenshot"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
artifact="$(dirname "$(dirname "$(readlink -f "$tactile")")")/report_screenshot.png"  # build/

cat >"$tmp/tiny.yaml" <<'YAML'
surfaces: {names: "3", resolution_mm: 3}
evaluation: {points: 1000}
reconstruction: {compare_method: none}
sensitivity: {surfaces: "3", spacings_mm: "25,30", tilts_deg: "0,4"}
rl: {iterations: 1, n_steps: 128, eval_episodes: 1}
pressure: {iterations: 2, eval_episodes: 5}
texture: {runs: 2, val_runs: 1, epochs: 2, patience: 1}
YAML
"$tactile" pipeline --quick --config "$tmp/tiny.yaml" -o "$tmp/run" 2>"$tmp/progress.txt" ||
  { cat "$tmp/progress.txt"; exit 1; }
if grep -q 'id="no-3d"' "$tmp/run/report.html"; then
  skip "this build has no three.js (npm was unavailable at configure time)"
fi

# No network: a network namespace of its own where unshare is allowed, and in any case
# every host name resolving to nothing and a dead proxy.
launcher=()
if unshare -n true 2>/dev/null; then launcher=(unshare -n); fi
"${launcher[@]}" "$chromium" --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader \
  --host-resolver-rules='MAP * ~NOTFOUND' --proxy-server=127.0.0.1:9 \
  --user-data-dir="$tmp/profile" --enable-logging=stderr --v=0 --virtual-time-budget=10000 \
  --window-size=700,560 --screenshot="$tmp/shot.png" "file://$tmp/run/report.html#view-0" \
  >"$tmp/chromium.txt" 2>&1 || true
grep 'CONSOLE' "$tmp/chromium.txt" >"$tmp/console.txt" || true
grep -Eq 'tactile-report: ready, [1-9][0-9]* 3D views' "$tmp/console.txt" ||
  { echo "the page did not log its marker:"; cat "$tmp/chromium.txt"; exit 1; }
if grep -v 'GL Driver Message' "$tmp/console.txt" | grep -Eiq 'uncaught|tactile-report: error|failed to load'; then
  echo "console errors:"; cat "$tmp/console.txt"; exit 1
fi
share=$(sed -n 's/.*tactile-report: canvas 0 [0-9x]* non-background \([0-9.]*\).*/\1/p' "$tmp/console.txt")
[ -n "$share" ] || { echo "no canvas statistics logged:"; cat "$tmp/console.txt"; exit 1; }
[ -s "$tmp/shot.png" ] || { echo "no screenshot"; exit 1; }
cp "$tmp/shot.png" "$artifact"
"$py" - "$tmp/shot.png" "$share" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, width = 8, b"", 0
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        width, height, depth, colour = struct.unpack(">IIBB", body[:10])
        assert depth == 8 and colour in (2, 6), (depth, colour)
        bpp = 3 if colour == 2 else 4
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
raw, stride = zlib.decompress(idat), width * bpp
rows, prev, i = [], bytearray(stride), 0
for _ in range(height):  # undo the PNG filters
    f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride]); i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b, c = prev[x], prev[x - bpp] if x >= bpp else 0
        p = a + b - c
        pred = [0, a, b, (a + b) // 2,
                a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else b if abs(p - b) <= abs(p - c) else c][f]
        line[x] = (line[x] + pred) & 255
    rows.append(line); prev = line
coloured = sum(1 for r in rows for x in range(0, stride, bpp)
               if max(r[x:x + 3]) - min(r[x:x + 3]) > 40)
share = coloured / (width * height)
print(f"report_browser: canvas non-background {sys.argv[2]}, coloured screenshot pixels {share:.4f}")
assert float(sys.argv[2]) > 0.02, "the 3D canvas is (almost) blank"
assert share > 0.005, "the screenshot shows no coloured reconstruction"
PY
