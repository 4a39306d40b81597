#!/usr/bin/env bash
# Builds the Debian packages with CPack, checks their Depends, installs tactile-core (with the
# CAD part) with dpkg and runs `tactile eval` from it on testdata.
#
# The machine stays clean: dpkg installs into a private root (--instdir) with a private
# package database (--admindir), both in a temporary folder removed at the end; the
# system's dpkg database and /usr are never written. --force-depends is needed because the
# private database knows no other package; the Depends are checked against the system's
# database instead (every package named must be installed here, as the build needed them).
# The packages' only maintainer script is CPack's `ldconfig` call for packages holding
# shared objects; it runs on the host (--force-script-chrootless: the private root has no
# shell to chroot into), where it only rebuilds the system's own library cache.
#   package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
command -v dpkg-deb >/dev/null || { echo "SKIP: dpkg-deb not found"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

(cd "$work" && cpack -G DEB -B "$work/packages" --config "$build/CPackConfig.cmake" \
  >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; echo "FAIL: cpack"; exit 1; }
core=$(ls "$work"/packages/tactile-core_*.deb)
cad=$(ls "$work"/packages/tactile-cad_*.deb 2>/dev/null || true)
ls -l "$work"/packages/*.deb | awk '{print $5, $9}' | sed "s|$work/packages/||"

for deb in "$work"/packages/*.deb; do
  depends=$(dpkg-deb -f "$deb" Depends)
  echo "$(basename "$deb"): Depends: $depends"
  # Every alternative group must be satisfied by an installed Debian package (or by us).
  IFS=',' read -ra groups <<<"$depends"
  for group in "${groups[@]}"; do
    ok=0
    IFS='|' read -ra alternatives <<<"$group"
    for alternative in "${alternatives[@]}"; do
      name=$(echo "$alternative" | sed 's/(.*//; s/ //g; s/:any//')
      case "$name" in tactile-*) ok=1 ;; esac
      dpkg-query -W -f='${Status}' "$name" 2>/dev/null | grep -q "install ok installed" && ok=1
    done
    [ "$ok" -eq 1 ] || { echo "FAIL: $(basename "$deb") depends on '$group', not a Debian package installed here"; exit 1; }
  done
done

root=$work/root
admin=$work/dpkg
mkdir -p "$root" "$admin/info" "$admin/updates"
: >"$admin/status"
: >"$admin/available"
dpkg --admindir="$admin" --instdir="$root" --force-depends --force-not-root \
  --force-script-chrootless --log=/dev/null -i "$core" $cad >"$work/dpkg.log" 2>&1 ||
  { cat "$work/dpkg.log"; echo "FAIL: dpkg -i"; exit 1; }

tactile=$root/usr/bin/tactile
[ -x "$tactile" ] || { echo "FAIL: $tactile not installed"; exit 1; }
"$tactile" make-surface 3 -o "$work/s3.stl"
"$tactile" reconstruct --contacts "$source/testdata/contacts/surface3.csv" -o "$work/r3.stl" \
  ${cad:+--step "$work/r3.stp"}
"$tactile" eval --reference "$work/s3.stl" --compared "$work/r3.stl" --json "$work/e.json"
/usr/bin/python3 - "$work/e.json" <<'PY'
import json, sys
stats = json.load(open(sys.argv[1]))
text = json.dumps(stats)
assert "c2m" in text, "no c2m in the installed tactile's JSON"
print("installed tactile eval: OK")
PY
echo "PASS"
