#!/usr/bin/env bash
# The main job: install and build if needed, show the device, run the demo into stinr-demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${BUILD_DIR:-build}
"$build/bin/stinr" info
"$build/bin/stinr" demo --out "${DEMO_OUT:-stinr-demo}" "$@"
