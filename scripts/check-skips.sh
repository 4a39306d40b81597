#!/usr/bin/env bash
# Fails when a test skipped that is not allowed to: reads ctest's JUnit report (`ctest
# --output-junit FILE --test-output-size-passed 1000000`, as `make test` writes
# build/junit.xml) and the allowed skips (tests/allowed_skips.txt: a regular expression
# matching the whole name, then the reason). Names: a ctest test that was skipped (exit
# code 77 of a CLI script, or a GoogleTest suite whose tests all skipped), or
# CTEST_NAME/Suite.Test for one GoogleTest test skipped inside a suite that passed
# (cmake/run_gtest_suite.cmake prints "tactile-gtest: skipped Suite.Test").
# Usage: scripts/check-skips.sh [JUNIT.xml [ALLOWED.txt]]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
junit=${1:-$root/build/junit.xml}
allowed=${2:-$root/tests/allowed_skips.txt}
[ -f "$junit" ] || { echo "check-skips: no JUnit report $junit (ctest --output-junit)"; exit 2; }
[ -f "$allowed" ] || { echo "check-skips: no list of allowed skips $allowed"; exit 2; }
exec /usr/bin/python3 - "$junit" "$allowed" <<'PY'
import re, sys
import xml.etree.ElementTree as ET

junit, allowed_path = sys.argv[1:3]
allowed = []
for number, line in enumerate(open(allowed_path, encoding="utf-8"), 1):
    line = line.strip()
    if not line or line.startswith("#"):
        continue
    parts = line.split(None, 1)
    if len(parts) < 2:
        sys.exit(f"check-skips: {allowed_path}:{number}: expected 'REGEX REASON'")
    allowed.append((re.compile(parts[0]), parts[1]))

skipped = []  # (name, why)
for case in ET.parse(junit).getroot().iter("testcase"):
    name, out = case.get("name"), case.findtext("system-out") or ""
    if case.get("status") == "notrun" or case.find("skipped") is not None:
        reason = next((l[len("SKIP: "):] for l in out.splitlines() if l.startswith("SKIP: ")), "")
        skipped.append((name, reason or "skipped"))
    for m in re.finditer(r"^tactile-gtest: skipped (\S+)$", out, re.M):
        skipped.append((f"{name}/{m.group(1)}", "skipped inside a passing suite"))

bad = []
for name, why in skipped:
    rule = next((r for r in allowed if r[0].fullmatch(name)), None)
    if rule:
        print(f"check-skips: allowed  {name}: {rule[1]}")
    else:
        bad.append(f"{name}: {why}")
if bad:
    print("check-skips: tests skipped that must run here (tests/allowed_skips.txt):")
    print("\n".join("  " + b for b in bad))
    sys.exit(1)
print(f"check-skips: {len(skipped)} skip(s), all allowed")
PY
