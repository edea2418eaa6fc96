// Timing of the eye model (Google Benchmark). Run: build/bench/eye_bench
// (add --benchmark_repetitions=9 --benchmark_report_aggregates_only=true for medians).
#include <benchmark/benchmark.h>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/zone_routine.h"

using namespace beeview::eye;

namespace {

void GenerateHoneybee(benchmark::State& state, BorderMethod border, bool thesis) {
  const ZoneRoutineOptions opt = thesis ? thesis_profile() : clean_profile();
  std::size_t n = 0;
  for (auto _ : state) {
    Eye eye = generate_eye(honeybee(), border, opt);
    n = eye.ommatidia.size();
    benchmark::DoNotOptimize(eye);
  }
  state.counters["ommatidia"] = static_cast<double>(n);
}

void FormatCsv(benchmark::State& state) {
  const Eye eye = generate_eye(honeybee(), BorderMethod::Linear, clean_profile());
  for (auto _ : state) benchmark::DoNotOptimize(format_ommatidia_csv(eye.ommatidia));
}

}  // namespace

BENCHMARK_CAPTURE(GenerateHoneybee, clean_linear, BorderMethod::Linear, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(GenerateHoneybee, clean_fritsch_carlson, BorderMethod::FritschCarlson, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(GenerateHoneybee, thesis_linear, BorderMethod::Linear, true)->Unit(benchmark::kMicrosecond);
BENCHMARK(FormatCsv)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
