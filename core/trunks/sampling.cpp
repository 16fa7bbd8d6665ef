#include "trunks/sampling.h"

#include <cmath>

#include "framework/rng.h"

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
                                          const CancelToken& cancel) {
  const auto& pts = cloud.points;
  std::size_t valid = 0;
  for (const auto& q : pts) valid += finite(q);
  std::vector<Eigen::Vector3f> out;
  const std::size_t want = std::min<std::size_t>(valid, static_cast<std::size_t>(p.sampleSize));
  out.reserve(want);
  if (want == valid) {
    for (const auto& q : pts)
      if (finite(q)) out.push_back(q);
    return out;
  }
  // Knuth's selection sampling (Algorithm S): keep point i with probability
  // (still needed) / (still available); exactly `want` points, uniformly. The
  // keep decision is applied without a branch (write always, advance by the
  // decision): at ~45 % kept, a branch would mispredict half the time.
  Rng rng = Rng::stream(p.seed, 1);
  out.resize(want + 1);
  std::size_t kept = 0;
  std::uint64_t needed = want, available = valid;
  std::uint64_t bits = 0;
  bool spare = false;
  Eigen::Vector3f* dst = out.data();
  const Eigen::Vector3f* src = pts.data();
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n && kept < want; ++i) {
    if ((i & 0xFFFF) == 0) cancel.check();
    const Eigen::Vector3f& q = src[i];
    if (!finite(q)) continue;
    // Compare in 32-bit fixed point (accurate to 2^-32, far below sampling
    // noise); one 64-bit draw serves two points.
    if (!spare) bits = rng.next();
    const std::uint64_t u = spare ? (bits & 0xFFFFFFFFull) : (bits >> 32);
    spare = !spare;
    const std::uint64_t keep = u * available < (needed << 32);
    dst[kept] = q;
    kept += keep;
    needed -= keep;
    --available;
  }
  out.resize(kept);
  return out;
}

}  // namespace orchard::trunks
