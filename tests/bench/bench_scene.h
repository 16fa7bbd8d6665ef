#pragma once
// The benchmark's input: a synthetic orchard seen by a ZED camera, cut to
// exactly the paper's 777,600 points per cloud (unorganized), and the same
// scene as the camera's organized 1280x720 cloud.
#include <memory>

#include "framework/cloud.h"
#include "framework/params.h"

namespace orchard::bench {

constexpr std::size_t kZedPoints = 777600;
std::shared_ptr<const PointCloud> zedCloud();  // rendered once per process
// The same scene as the ZED camera gives it: organized 1280x720, NaN where
// nothing is seen (the "organized 1280x720 synthetic ZED cloud").
std::shared_ptr<const PointCloud> zedCloudOrganized();

// One parameter per stage, for "re-run after a change in stage k" benchmarks.
extern const char* const kStageKeys[6];

// Alternates a parameter between its value and a nearby one, so every
// iteration is a real change (a repeated value would be served from the cache).
class ParamToggle {
 public:
  ParamToggle(const ParamSet& params, std::string key);
  void next(ParamSet& params);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
  double a_, b_;
  bool flip_ = false;
};

}  // namespace orchard::bench
