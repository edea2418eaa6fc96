#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd "${BEEVIEW_BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)"
