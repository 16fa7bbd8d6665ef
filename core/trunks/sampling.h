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
// (selection sampling: one pass, no index shuffle, cache friendly). All finite
// points when the cloud has fewer.
std::vector<Eigen::Vector3f> randomSample(const PointCloud& cloud, const SamplingParams& p,
                                          const CancelToken& cancel = {});

}  // namespace orchard::trunks
