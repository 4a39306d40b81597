#!/usr/bin/env bash
# example.doc_quotes: doc/examples.md quotes every examples/NN_name.cpp from its first
# #include to its end, verbatim.
set -euo pipefail
root=$1
status=0
for src in "$root"/examples/[0-9][0-9]_*.cpp; do
  /usr/bin/python3 - "$src" "$root/doc/examples.md" <<'PY' || status=1
import sys
src, doc = open(sys.argv[1]).read(), open(sys.argv[2]).read()
body = src[src.index('#include'):]
if body not in doc:
    sys.exit(f"doc/examples.md does not quote {sys.argv[1]} as it is now")
PY
done
[ "$status" -eq 0 ] && echo "ok"
exit "$status"
