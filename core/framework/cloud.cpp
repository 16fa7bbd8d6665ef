#include "framework/cloud.h"

#include <cmath>

namespace orchard {

std::size_t PointCloud::countFinite() const {
  std::size_t n = 0;
  for (const auto& p : points) n += std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
  return n;
}

}  // namespace orchard
