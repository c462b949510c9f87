#!/usr/bin/env bash
# Installs what is missing, builds pileplan (Release) and runs it on an example scene.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
pileplan_ensure_deps
pileplan_configure_and_build build -DPILEPLAN_BUILD_TESTS=OFF -DPILEPLAN_BUILD_BENCHMARKS=OFF
./build/src/pileplan --version
