#include "trunks/point_draw.h"

#include <algorithm>

#include "framework/simd_clones.h"

namespace orchard::trunks {

// Finite: one comparison instead of three isfinite calls (a NaN or infinite
// coordinate makes the sum NaN or infinite, and then s - s is NaN).
// The coordinates read as floats (finite?) and as their bits (the hash):
// through a may_alias type, which is how the bits of a float may be read in
// place without memcpy per coordinate (that kept the loop scalar).
ORCHARD_AVX2_CLONES
void drawPoints(const Eigen::Vector3f* points, std::size_t n, std::uint32_t seedMix, std::uint32_t* draw,
                std::uint8_t* ok) {
  using Bits = std::uint32_t __attribute__((may_alias));
  const float* xyz = n ? points[0].data() : nullptr;
  const Bits* bits = reinterpret_cast<const Bits*>(xyz);
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const float s = xyz[3 * i] + xyz[3 * i + 1] + xyz[3 * i + 2];
    ok[i] = s - s == 0.0f ? 1 : 0;
    draw[i] = mixBits((bits[3 * i] * 0x9e3779b1u) ^ (bits[3 * i + 1] * 0x85ebca77u) ^ (bits[3 * i + 2] * 0xc2b2ae3du) ^
                      seedMix);
  }
}

ORCHARD_AVX2_CLONES
std::uint32_t largestDraw(const std::uint32_t* draw, std::size_t n) {
  std::uint32_t m = 0;
#pragma omp simd reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, draw[i]);
  return m;
}

DrawCut smallestDraws(const std::uint32_t* draw, const std::uint8_t* eligible, std::size_t n, std::size_t want,
                      const std::uint32_t* counted) {
  std::vector<std::uint32_t> own;
  if (!counted) {
    own.assign(kDrawBins, 0);
    for (std::size_t i = 0; i < n; ++i) own[draw[i] >> 16] += eligible ? eligible[i] : 1u;
    counted = own.data();
  }
  const std::uint32_t* histogram = counted;
  std::size_t below = 0;
  std::uint32_t bin = 0;
  while (bin < 65535 && below + histogram[bin] < want) below += histogram[bin++];
  std::vector<std::uint32_t> edge;  // the draws of that bin: about n / 65,536
  for (std::size_t i = 0; i < n; ++i)
    if (draw[i] >> 16 == bin && (!eligible || eligible[i])) edge.push_back(draw[i]);
  DrawCut cut;
  if (want <= below || edge.empty()) {  // want == 0
    cut.last = bin << 16;
    return cut;
  }
  const std::size_t fromEdge = std::min(want - below, edge.size());
  std::nth_element(edge.begin(), edge.begin() + static_cast<long>(fromEdge - 1), edge.end());
  cut.last = edge[fromEdge - 1];
  cut.ties = fromEdge - static_cast<std::size_t>(
                            std::count_if(edge.begin(), edge.end(), [&](std::uint32_t d) { return d < cut.last; }));
  return cut;
}

}  // namespace orchard::trunks
