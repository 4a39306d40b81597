#!/usr/bin/env bash
# End-to-end: a probing recording synthesised here (an independent forward kinematics of
# the OpenMANIPULATOR-X in Python, doc/kinematics.md) -> tactile contacts extract /
# merge and tactile reconstruct --recording, and their bad-input paths.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "synthesise the recording"

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"

# 3 x 3 grid of vertical approaches; module flat except a known tilt; 100 Hz.
"$py" - "$tmp" <<'PY'
import json, math, sys
out = sys.argv[1]
G = 9.80665
def fk(q, offset=0.0):
    # Arm plane (r, z): joint 2 at (0, 77); positive pitch turns a link down.
    def turn(v, a):
        return (v[0] * math.cos(a) + v[1] * math.sin(a), -v[0] * math.sin(a) + v[1] * math.cos(a))
    r, z = 0.0, 77.0
    for vec, angle in (((24.0, 128.0), q[1]), ((124.0, 0.0), q[1] + q[2]),
                       ((126.0 + offset, 0.0), q[1] + q[2] + q[3])):
        d = turn(vec, angle)
        r, z = r + d[0], z + d[1]
    return (r * math.cos(q[0]), r * math.sin(q[0]), z)
def acc_for_normal(n, yaw):
    # the module's face normal n (base frame); sensor = Rz(yaw) * shortest tilt.
    c, s = math.cos(-yaw), math.sin(-yaw)
    nl = (c * n[0] - s * n[1], s * n[0] + c * n[1], n[2])
    # gravity reaction in the sensor frame = tilt^T * up = reflection of nl's horizontal part
    return (-nl[0] * G, -nl[1] * G, nl[2] * G)
rows = []
plan = {"rows": 3, "cols": 3, "spacing_mm": 20, "module_offset_mm": 0, "points": []}
truth = []
t = 0.0
for r in range(3):
    for c in range(3):
        q = [0.25 * (c - 1), 0.15 + 0.12 * r, 0.1, math.pi / 2 - 0.25 - 0.12 * r]
        p = fk(q)
        plan["points"].append({"row": r, "col": c, "x": p[0], "y": p[1]})
        tilt = math.radians(8.0) if (r, c) == (1, 1) else 0.0
        n = (math.sin(tilt), 0.0, math.cos(tilt))
        truth.append((r, c) + p + n)
        def frame(qq, baro, normal):
            global t
            a = acc_for_normal(normal, qq[0])
            rows.append([t] + list(a) + [0, 0, 0, baro] + list(qq) + [0, 0.2, 0.1, 0.05])
            t += 0.01
        up = (0.0, 0.0, 1.0)
        if not rows:  # 1.2 s of hover above the first point (calibration, Section 4.1.2)
            for i in range(120):
                frame([q[0], q[1] - 0.06, q[2], q[3]], 0.0, up)
        for i in range(30):
            frame([q[0], q[1] - 0.002 * (30 - i), q[2], q[3]], 0.0, up)
        for i in range(8):
            frame(q, 25.0 * i, up)
        for i in range(40):
            frame(q, 200.0, n)
        for i in range(30):
            frame([q[0], q[1] - 0.002 * i, q[2], q[3]], 0.0, up)
with open(out + "/session.csv", "w") as f:
    f.write("t,ax,ay,az,gx,gy,gz,baro,j1,j2,j3,j4,e1,e2,e3,e4\n")
    for row in rows:
        f.write(",".join(repr(float(v)) for v in row) + "\n")
with open(out + "/plan.json", "w") as f:
    json.dump(plan, f)
with open(out + "/truth.csv", "w") as f:
    for v in truth:
        f.write(",".join(repr(float(x)) for x in v) + "\n")
PY

"$tactile" contacts extract --recording "$tmp/session.csv" --grid "$tmp/plan.json" \
  -o "$tmp/contacts.csv" --report "$tmp/report.json" >"$tmp/stdout"
grep -q "9 contact cycles, 9 of 9 grid points probed, 0 off plan" "$tmp/stdout"
# Positions and normals against the Python truth.
"$py" - "$tmp" <<'PY'
import csv, math, sys
d = sys.argv[1]
truth = {(int(float(v[0])), int(float(v[1]))): [float(x) for x in v[2:]]
         for v in csv.reader(open(d + "/truth.csv"))}
got = list(csv.DictReader(open(d + "/contacts.csv")))
assert len(got) == 9, len(got)
for g in got:
    t = truth[(int(g["row"]), int(g["col"]))]
    dp = math.dist([float(g[k]) for k in "xyz"], t[:3])
    dn = math.dist([float(g[k]) for k in ("nx", "ny", "nz")], t[3:])
    assert dp < 1e-6, (g, t, dp)
    assert dn < 1e-6, (g, t, dn)
    assert g["flags"] == "0", g
print("contacts match the independent kinematics")
PY
grep -q '"stable_hold": true' "$tmp/report.json"

"$tactile" reconstruct --recording "$tmp/session.csv" --grid "$tmp/plan.json" \
  -o "$tmp/surface.stl" --contacts-out "$tmp/c2.csv" --summary "$tmp/s.json" >/dev/null
[ -s "$tmp/surface.stl" ] && cmp -s "$tmp/contacts.csv" "$tmp/c2.csv"

# Calibration on the hover (Eqs 4.7-4.14): this recording has no sensor errors, so the
# contacts must not move.
"$tactile" contacts extract --recording "$tmp/session.csv" --grid "$tmp/plan.json" \
  --calibrate-hover 1.0 --normal-from madgwick -o "$tmp/calibrated.csv" >/dev/null
"$py" - "$tmp" <<'PY'
import csv, math, sys
d = sys.argv[1]
a = list(csv.DictReader(open(d + "/contacts.csv")))
b = list(csv.DictReader(open(d + "/calibrated.csv")))
for x, y in zip(a, b):
    assert math.dist([float(x[k]) for k in "xyz"], [float(y[k]) for k in "xyz"]) < 1e-9
    # Madgwick from a gyro that is zero here: the tilt comes from the accelerometer only
    assert math.dist([float(x[k]) for k in ("nx", "ny", "nz")],
                     [float(y[k]) for k in ("nx", "ny", "nz")]) < 0.2, (x, y)
PY

# Re-collect contact (1, 1) and merge: the new one replaces the old by grid index.
{ head -1 "$tmp/contacts.csv"; grep '^1,1,' "$tmp/contacts.csv" | awk -F, 'BEGIN{OFS=","}{$5=$5+1; print}'; } >"$tmp/redo.csv"
"$tactile" contacts merge "$tmp/contacts.csv" "$tmp/redo.csv" -o "$tmp/merged.csv" >/dev/null
[ "$(grep -c . "$tmp/merged.csv")" -eq 10 ]
z_new=$(grep '^1,1,' "$tmp/redo.csv" | cut -d, -f5)
z_merged=$(grep '^1,1,' "$tmp/merged.csv" | cut -d, -f5)
awk -v a="$z_new" -v b="$z_merged" 'BEGIN { exit !(a - b < 1e-9 && b - a < 1e-9) }'

# Bad input: one line, exit 2, nothing written.
head -n 560 "$tmp/session.csv" >"$tmp/short.csv"
expect_error "planned grid points have no contact" "$tmp/out.csv" \
  contacts extract --recording "$tmp/short.csv" --grid "$tmp/plan.json" -o "$tmp/out.csv"
"$tactile" contacts extract --recording "$tmp/short.csv" --grid "$tmp/plan.json" --partial \
  -o "$tmp/partial.csv" >/dev/null
expect_error "has a hole" "$tmp/out.csv" contacts merge "$tmp/partial.csv" -o "$tmp/out.csv"
cut -d, -f1-7 "$tmp/session.csv" >"$tmp/nobaro.csv"
expect_error "no barometer" "$tmp/out.stl" \
  reconstruct --recording "$tmp/nobaro.csv" --grid "$tmp/plan.json" -o "$tmp/out.stl"
sed '5s/^\([^,]*\),[^,]*/\1,nan/' "$tmp/session.csv" >"$tmp/nan.csv"
expect_error "nan.csv: line 5: column 'ax' is not a finite number" "$tmp/out.csv" \
  contacts extract --recording "$tmp/nan.csv" --grid "$tmp/plan.json" -o "$tmp/out.csv"
sed '6s/^[^,]*/0/' "$tmp/session.csv" >"$tmp/time.csv"
expect_error "does not increase" "$tmp/out.csv" \
  contacts extract --recording "$tmp/time.csv" --grid "$tmp/plan.json" -o "$tmp/out.csv"
expect_error "hover" "$tmp/out.csv" \
  contacts extract --recording "$tmp/session.csv" --grid "$tmp/plan.json" --calibrate-hover 500 \
  -o "$tmp/out.csv"
printf '{"rows": 3}' >"$tmp/badplan.json"
expect_error "badplan.json: 'cols' must be an integer" "$tmp/out.csv" \
  contacts extract --recording "$tmp/session.csv" --grid "$tmp/badplan.json" -o "$tmp/out.csv"
expect_error "unknown recording format" "$tmp/out.csv" \
  contacts extract --recording "$tmp/plan.json" --grid "$tmp/plan.json" -o "$tmp/out.csv"
echo "contacts CLI: all checks passed"
