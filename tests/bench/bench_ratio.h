#pragma once
// Ratios between benchmarks of one run, printed after the table: the figure an
// issue asks for ("plain PCL / ours >= 15x") is then read off the same run on
// the same machine, never put together from two runs.
//   const bool kRatio = orchard::bench::ratio("BM_Slow", "BM_Fast", "what");
// Each side is the median of its repetitions (the "median" aggregate when
// Google Benchmark reports one), by real time. A pair with a side left out by
// --benchmark_filter is not printed.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace orchard::bench {

// Registers "what: slow / fast"; returns true (for a static initialiser).
bool ratio(std::string slow, std::string fast, std::string what);

// The default display reporter, followed by the registered ratios.
class RatioReporter : public benchmark::BenchmarkReporter {
 public:
  RatioReporter();
  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> display_;
  std::map<std::string, std::vector<double>> seconds_;  // per benchmark (its name up to the first '/')
  std::map<std::string, double> medians_;
};

}  // namespace orchard::bench
