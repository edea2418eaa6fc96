#!/usr/bin/env bash
# Configures and builds the one sanitizer build (default ./build-san) that
# scripts/test-sanitizers.sh and scripts/fuzz.sh share: clang 14, ASan +
# UBSan, -O1 with line tables, assertions on (no NDEBUG: Eigen's and
# nlohmann's checks stay), libFuzzer's coverage instrumentation, the tests
# and the fuzzers; no benchmarks, no Python module. Installs what is missing
# first. Idempotent.
#   bash scripts/sanitizer-build.sh [TARGET ...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --fuzz
BUILD_DIR=${BEEVIEW_SAN_BUILD_DIR:-build-san}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DBEEVIEW_SANITIZE=address,undefined -DBEEVIEW_FUZZ=ON
fi
cmake --build "$BUILD_DIR" -j "$(nproc)" ${1:+--target "$@"}
