#!/usr/bin/env bash
# Configures and builds beeview in ./build (Release, Ninja). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BEEVIEW_BUILD_DIR:-build}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release ${BEEVIEW_CMAKE_ARGS:-}
fi
cmake --build "$BUILD_DIR" -j "$(nproc)"
