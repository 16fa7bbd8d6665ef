#include "bench_ratio.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace orchard::bench {
namespace {

struct Pair {
  std::string slow, fast, what;
};

std::vector<Pair>& pairs() {
  static std::vector<Pair> p;
  return p;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

bool ratio(std::string slow, std::string fast, std::string what) {
  pairs().push_back({std::move(slow), std::move(fast), std::move(what)});
  return true;
}

RatioReporter::RatioReporter() : display_(benchmark::CreateDefaultDisplayReporter()) {}

bool RatioReporter::ReportContext(const Context& context) { return display_->ReportContext(context); }

void RatioReporter::ReportRuns(const std::vector<Run>& runs) {
  display_->ReportRuns(runs);
  for (const Run& r : runs) {
    if (r.error_occurred) continue;
    const std::string& name = r.run_name.function_name;
    const double s = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
    if (r.run_type == Run::RT_Iteration)
      seconds_[name].push_back(s);
    else if (r.aggregate_name == "median")
      medians_[name] = s;
  }
}

void RatioReporter::Finalize() {
  display_->Finalize();
  auto of = [&](const std::string& name, double& s) {
    if (const auto m = medians_.find(name); m != medians_.end()) return s = m->second, true;
    const auto it = seconds_.find(name);
    if (it == seconds_.end() || it->second.empty()) return false;
    s = median(it->second);
    return true;
  };
  std::ostream& out = GetOutputStream();
  for (const Pair& p : pairs()) {
    double slow = 0, fast = 0;
    if (!of(p.slow, slow) || !of(p.fast, fast) || !(fast > 0)) continue;
    char line[512];
    std::snprintf(line, sizeof line, "ratio  %s: %.3g ms / %.3g ms = %.1fx  (%s / %s, medians, this run)\n",
                  p.what.c_str(), 1e3 * slow, 1e3 * fast, slow / fast, p.slow.c_str(), p.fast.c_str());
    out << line;
  }
  out.flush();
}

}  // namespace orchard::bench
