#include "trunks/sampling.h"

#include <cmath>

#include <algorithm>
#include <cstdint>
#include <memory>

#include "trunks/point_draw.h"

namespace orchard::trunks {

const ParamBindings<SamplingParams>& SamplingParams::bindings() {
  static const auto bindings = ParamBindings<SamplingParams>()
      .add(&SamplingParams::seed, ParamSpec::integer("seed", "Seed", 1, 0, 2147483647, "",
                         "Seed of every random choice in the pipeline (sampling, RANSAC, coin "
                         "exploration): the same input, parameters and seed give the same result."))
      .add(&SamplingParams::sampleSize, ParamSpec::integer("sample_size", "K_Sampling - sample size", 350000, 1000, 10000000, "points",
                         "Number of points randomly drawn from the cloud for the ground-plane fit "
                         "and the density map (paper: 350000)."));
  return bindings;
}

namespace {
// One comparison instead of three isfinite calls: a NaN or infinite coordinate
// makes the sum NaN or infinite, and then s - s is NaN.
inline bool finite(const Eigen::Vector3f& p) {
  const float s = p.x() + p.y() + p.z();
  return s - s == 0.0f;
}
}  // namespace

std::vector<Eigen::Vector3f> randomSample(const PointCloud& cloud, const SamplingParams& p,
                                          const CancelToken& cancel, std::size_t* finiteCount,
                                          std::vector<std::uint32_t>* draws) {
  const auto& pts = cloud.points;
  const std::size_t n = pts.size();
  // Pass 1: each point's draw (see point_draw.h), whether it is finite, and
  // the histogram the cut is found from (counted here: one pass less). The
  // buffers are written whole, so they are not zero-filled first (4.5 MB a
  // run on a ZED cloud).
  const std::uint32_t seedMix = drawSeed(p.seed, 1);
  const std::unique_ptr<std::uint32_t[]> draw(new std::uint32_t[n]);
  const std::unique_ptr<std::uint8_t[]> ok(new std::uint8_t[n]);
  std::vector<std::uint32_t> histogram(kDrawBins, 0);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 0x3FFFF) == 0) cancel.check();
    ok[i] = finite(pts[i]);
    draw[i] = pointDraw(pts[i], seedMix);
    histogram[draw[i] >> 16] += ok[i];
    valid += ok[i];
  }
  if (finiteCount) *finiteCount = valid;
  std::vector<Eigen::Vector3f> out;
  const std::size_t want = std::min<std::size_t>(valid, static_cast<std::size_t>(p.sampleSize));
  if (draws) draws->clear();
  if (want == valid) {
    out.reserve(want);
    for (std::size_t i = 0; i < n; ++i)
      if (ok[i]) {
        out.push_back(pts[i]);
        if (draws) draws->push_back(draw[i]);
      }
    return out;
  }
  DrawCut cut = smallestDraws(draw.get(), ok.get(), n, want, histogram.data());
  // Pass 2, in cloud order. The keep decision is applied without a branch
  // (write always, advance by the decision): at ~45 % kept, a branch would
  // mispredict half the time.
  out.resize(want + 1);
  std::vector<std::uint32_t> keptDraws(draws ? want + 1 : 0);
  Eigen::Vector3f* dst = out.data();
  std::uint32_t* dstDraw = draws ? keptDraws.data() : nullptr;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n && kept < want; ++i) {
    if ((i & 0x3FFFF) == 0) cancel.check();
    std::size_t keep = ok[i] & (draw[i] < cut.last);
    if (ok[i] && draw[i] == cut.last && cut.ties > 0) keep = 1, --cut.ties;
    dst[kept] = pts[i];
    if (dstDraw) dstDraw[kept] = draw[i];
    kept += keep;
  }
  out.resize(kept);
  if (draws) {
    keptDraws.resize(kept);
    *draws = std::move(keptDraws);
  }
  return out;
}

}  // namespace orchard::trunks
