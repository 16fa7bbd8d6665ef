#pragma once
// What a stage reports about one run: its time and named counts (points kept,
// candidates found...). Intermediate products live in the pipeline's Frame.
#include <string>
#include <utility>
#include <vector>

namespace orchard {

struct StageReport {
  std::string id;
  std::string label;
  double ms = 0;
  bool reused = false;  // output taken from the cache; ms is the time of the run that made it
  std::vector<std::pair<std::string, double>> counts;

  void count(const std::string& name, double value) { counts.emplace_back(name, value); }
  double countOf(const std::string& name, double missing = -1) const {
    for (const auto& [n, v] : counts)
      if (n == name) return v;
    return missing;
  }
};

}  // namespace orchard
