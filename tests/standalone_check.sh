#!/usr/bin/env bash
# A clone must stand alone: no file of the project outside docs/ may name the folder of
# development material that sits beside the repository (its name is spelt in two pieces
# here so that this script does not name it). Run by CTest from the source tree.
set -euo pipefail
cd "$(dirname "$0")/.."
needle="../""shared"
hits=$(grep -rIlF --exclude-dir=.git --exclude-dir='build*' --exclude-dir=docs \
  --exclude-dir=.cache -e "$needle" . || true)
if [ -n "$hits" ]; then
  echo "error: these files name '$needle', which a user's clone does not have; copy what they" >&2
  echo "need into the project (tests/data/, with a NOTICE) and point them there:" >&2
  echo "$hits" | sed 's/^/  /' >&2
  exit 1
fi
echo "no file outside docs/ names '$needle'"
