#include "framework/pipeline.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "framework/errors.h"

namespace orchard {

int StageParams::check(const std::string& key) const {
  const int i = all_.indexOf(key);
  if (i < 0) throw ParamError("unknown parameter '" + key + "'");
  if (i >= visible_)
    throw ParamError("parameter '" + key +
                     "' belongs to a later stage; a stage may read only its own and upstream parameters");
  return i;
}

std::uint64_t hashCombine(std::uint64_t seed, std::uint64_t value) {
  // 64-bit variant of boost::hash_combine with a splitmix finaliser.
  std::uint64_t x = seed ^ (value + 0x9E3779B97F4A7C15ull + (seed << 6) + (seed >> 2));
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void addRepeatJson(const RepeatedRun& run, nlohmann::json& results) {
  results["timings_ms"]["total"] = run.medianTotalMs;
  results["repeat"] = run.repeat;
}

void addRunReportJson(const RunReport& report, nlohmann::json& results) {
  nlohmann::json stages = nlohmann::json::array();
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& s : report.stages) {
    nlohmann::json counts = nlohmann::json::object();
    for (const auto& [k, v] : s.counts) counts[k] = v;
    stages.push_back({{"id", s.id}, {"label", s.label}, {"ms", s.ms}, {"reused", s.reused}, {"counts", counts}});
    timings[s.id] = s.ms;
  }
  timings["total"] = report.totalMs();
  results["stages"] = std::move(stages);
  results["timings_ms"] = std::move(timings);
}

double medianOf(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::uint64_t hashDouble(double v) {
  if (v == 0) v = 0;  // +0 and -0 are the same value
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

}  // namespace orchard
