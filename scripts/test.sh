#!/usr/bin/env bash
# The whole test suite: install and build if needed, then ctest (ends with ctest's summary).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${BUILD_DIR:-build}
# The fuzz targets, where clang++ made them a target (tests/cli/cli_tests.cmake): built here,
# before the tests, not inside one.
if cmake --build "$build" --target help | grep stinr_fuzzers >/dev/null; then  # not -q: gmake would see a closed pipe
  cmake --build "$build" --target stinr_fuzzers -j"$(nproc)"
fi
cd "$build"
ctest --output-on-failure --parallel 2 "$@"
