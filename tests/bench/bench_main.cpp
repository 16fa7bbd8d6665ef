// main() of the benchmarks: the programs' memory policy first, so that the
// figures are those of the GUI and the CLI (framework/memory_policy.h).
#include <benchmark/benchmark.h>

#include "framework/memory_policy.h"

int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
