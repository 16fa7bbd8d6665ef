#pragma once
// Stage 1: random sampling of the cloud XYZ into XYZ_S (K_Sampling points).
#include <cstdint>
#include <vector>

#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"

namespace orchard::trunks {

struct SamplingParams {
  std::uint64_t seed = 1;
  int sampleSize = 350000;  // K_Sampling
  static const ParamBindings<SamplingParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// K_Sampling finite points chosen uniformly without replacement, in cloud order
// (two passes, no index shuffle, cache friendly). All finite points when the
// cloud has fewer. A point's draw is a hash of its coordinates and the seed,
// and the K smallest draws are kept: the sample is the same set of points
// whatever the cloud's order (organized, shuffled, NaNs stripped), so those
// forms of one cloud get the same plane and the same density map.
// finiteCount, when given, receives the number of finite points of the cloud
// (counted anyway); draws, each sample point's draw (for later choices among
// the sample: RANSAC's pool, the sampling model's subset).
std::vector<Eigen::Vector3f> randomSample(const PointCloud& cloud, const SamplingParams& p,
                                          const CancelToken& cancel = {}, std::size_t* finiteCount = nullptr,
                                          std::vector<std::uint32_t>* draws = nullptr);

}  // namespace orchard::trunks
