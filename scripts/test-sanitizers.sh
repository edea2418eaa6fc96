#!/usr/bin/env bash
# Runs the whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# in the shared sanitizer build (scripts/sanitizer-build.sh: clang, -O1,
# ./build-san). Any sanitizer report fails the test that triggered it
# (-fno-sanitize-recover, halt_on_error). Installs what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/sanitizer-build.sh
BUILD_DIR=${BEEVIEW_SAN_BUILD_DIR:-build-san}
# The bad-input corpus adds fast_unwind_on_malloc=0 for its own runs (full
# allocation stacks through libraries without frame pointers, so that
# tests/lsan.supp can name the one third-party leak it suppresses); everywhere
# else it would make scene loading several times slower.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
cd "$BUILD_DIR"
# Left out here (they run in the normal suite): the Slurm cluster and the
# option-space test (labels, tests/CMakeLists.txt), and two tests that render
# the same season shards and sampling comparisons other sanitized tests cover,
# for a minute and a half of the 2-core CI's 25 minutes.
ctest --output-on-failure -j "$(nproc)" -LE "slurm|optionspace" \
  -E "CliSeason.FourShardsGiveExactlyTheFramesOfOneProcessAndVerifyPasses|CliBench.AdaptiveBeatsUniformSamplingWithTheSameRaysOnTheDemoWorld|^Render.TestCanvasRendersUprightAndUnmirrored$"
# This test passes under ASan and UBSan, but LeakSanitizer's own tracer
# crashes in it at exit ("Tracer caught signal 11"), every time in this build
# (not yet diagnosed: it reads a PPM through the OpenImageIO plugin): it runs
# with the leak check off until that is understood.
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure -R "^Render.TestCanvasRendersUprightAndUnmirrored$"
