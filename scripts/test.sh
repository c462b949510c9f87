#!/usr/bin/env bash
# Installs what is missing, builds pileplan (Release) and runs the whole CTest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
pileplan_ensure_deps
pileplan_configure_and_build build
ctest --test-dir build --output-on-failure -j2 --timeout 600
