// main() of the benchmarks: the programs' memory policy first, so that the
// figures are those of the GUI and the CLI (framework/memory_policy.h); the
// registered ratios after the table (bench_ratio.h).
#include <benchmark/benchmark.h>

#include "bench_ratio.h"
#include "framework/memory_policy.h"

int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  orchard::bench::RatioReporter reporter;  // the table, then the ratios (bench_ratio.h)
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
