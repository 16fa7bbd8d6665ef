// main() of the benchmarks: the programs' memory policy first, so that the
// figures are those of the GUI and the CLI (framework/memory_policy.h); the
// registered ratios after the table (bench_ratio.h). The stages run on one
// worker thread unless a benchmark says otherwise or ORCHARD_BENCH_THREADS=N
// is set (framework/worker_threads.h): figures "on one thread" are that.
#include <benchmark/benchmark.h>

#include "bench_ratio.h"
#include "framework/memory_policy.h"
#include "framework/worker_threads.h"

#include <cstdlib>

int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();
  const char* threads = std::getenv("ORCHARD_BENCH_THREADS");
  orchard::setWorkerThreads(threads ? std::atoi(threads) : 1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  orchard::bench::RatioReporter reporter;  // the table, then the ratios (bench_ratio.h)
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
