#pragma once
// The benchmark's input: a synthetic orchard seen by a ZED camera, cut to
// exactly the paper's 777,600 points per cloud.
#include <memory>

#include "framework/cloud.h"

namespace orchard::bench {

constexpr std::size_t kZedPoints = 777600;
std::shared_ptr<const PointCloud> zedCloud();  // rendered once per process

}  // namespace orchard::bench
