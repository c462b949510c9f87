#!/usr/bin/env bash
# Installs what is missing, builds pileplan (Release) and runs the whole CTest suite.
#   scripts/test.sh                    Release build in build/, all tests, then the install check
#   scripts/test.sh --with-sanitizers  also an ASan+UBSan build in build-asan/, all tests again
#   scripts/test.sh --sanitizers-only  only the ASan+UBSan build and its run
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh

release=1 sanitize=0
case "${1:-}" in
  "") ;;
  --with-sanitizers) sanitize=1 ;;
  --sanitizers-only) release=0 sanitize=1 ;;
  *) echo "usage: scripts/test.sh [--with-sanitizers|--sanitizers-only]" >&2; exit 2 ;;
esac

pileplan_ensure_deps
if [ "$release" = 1 ]; then
  pileplan_configure_and_build build all -DPILEPLAN_BUILD_TESTS=ON -DPILEPLAN_BUILD_BENCHMARKS=ON
  ctest --test-dir build --output-on-failure -j2 --timeout 600
  # The installed package builds and runs in a consumer (examples/embed).
  bash scripts/install_check.sh build
fi
if [ "$sanitize" = 1 ]; then
  pileplan_configure_and_build build-asan all -DPILEPLAN_SANITIZE=ON -DPILEPLAN_BUILD_TESTS=ON \
    -DPILEPLAN_BUILD_BENCHMARKS=OFF
  # halt_on_error: a sanitizer report fails the test that caused it.
  # tests/lsan.supp names the one third-party leak (urdfdom, on a malformed URDF).
  ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
    ctest --test-dir build-asan --output-on-failure -j2 --timeout 900
fi
