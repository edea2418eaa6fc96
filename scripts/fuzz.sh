#!/usr/bin/env bash
# Runs the libFuzzer harnesses (tests/fuzz), each for SECONDS seconds (default
# 60) from the committed seed corpus, FUZZ_JOBS at a time (default: one per
# core; each fuzzer is one process on one core). They come from the shared
# sanitizer build (scripts/sanitizer-build.sh: clang, ASan + UBSan,
# ./build-san). New inputs go to build-san/corpus/<name>, crashes to
# build-san/crashes/<name>. Any crash fails the script.
#   bash scripts/fuzz.sh [SECONDS] [NAME ...]
# Prints one summary line per fuzzer: executions, coverage, corpus size.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
if ! [[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] || [ "$SECONDS_EACH" -lt 1 ]; then
  echo "fuzz.sh: the first argument is the seconds per fuzzer (a whole number >= 1), got '$SECONDS_EACH'" >&2
  exit 2
fi
shift || true
# FUZZ_SEED=N makes a run repeatable (CI); default: libFuzzer picks one.
SEED_ARG=()
if [ -n "${FUZZ_SEED:-}" ]; then SEED_ARG=(-seed="$FUZZ_SEED"); fi
NAMES=("$@")
if [ ${#NAMES[@]} -eq 0 ]; then
  NAMES=($(cd tests/fuzz/corpus && ls))
fi
targets=()
for name in "${NAMES[@]}"; do targets+=("fuzz_$name"); done
bash scripts/sanitizer-build.sh "${targets[@]}"
BUILD_DIR=${BEEVIEW_SAN_BUILD_DIR:-build-san}
ABS_BUILD_DIR=$(cd "$BUILD_DIR" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:fast_unwind_on_malloc=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
JOBS=${FUZZ_JOBS:-$(nproc)}
# One fuzzer: runs it and writes ok or CRASH to <log>.result.
fuzz_one() {
  local name=$1
  local bin="$BUILD_DIR/tests/fuzz/fuzz_$name"
  local work="$ABS_BUILD_DIR/corpus/$name"  # absolute: fuzz_cli runs each input in a folder of its own
  local crashes="$ABS_BUILD_DIR/crashes/$name"
  local log="$BUILD_DIR/fuzz_$name.log"
  mkdir -p "$work" "$crashes"
  if "$bin" -max_total_time="$SECONDS_EACH" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 "${SEED_ARG[@]}" -artifact_prefix="$crashes/" "$work" "$PWD/tests/fuzz/corpus/$name" >"$log" 2>&1; then
    echo ok >"$log.result"
  else
    echo CRASH >"$log.result"
  fi
}
running=0
for name in "${NAMES[@]}"; do
  fuzz_one "$name" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
status=0
for name in "${NAMES[@]}"; do
  log="$BUILD_DIR/fuzz_$name.log"
  result=$(cat "$log.result" 2>/dev/null || echo CRASH)
  if [ "$result" != ok ]; then status=1; fi
  cov=$(grep -E '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -1 |
        grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' || true)
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
  echo "fuzz $name: $result, ${execs:-?} executions in ${SECONDS_EACH} s, ${cov:-no coverage line} (log: $log)"
  if [ "$result" != ok ]; then
    grep -E 'ERROR|SUMMARY|fuzz:|Test unit written' "$log" | head -20 || true
  fi
done
exit $status
