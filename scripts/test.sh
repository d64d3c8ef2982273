#!/usr/bin/env bash
# The whole test suite: install and build if needed, then ctest (ends with ctest's summary).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure --parallel 2 "$@"
