#include "trunks/sampling.h"

#include <cmath>

#include <algorithm>
#include <cstdint>
#include <memory>

#include "framework/worker_threads.h"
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
// A part's histogram costs 256 KB to clear and to sum: worth it from about
// this many points a part.
constexpr std::size_t kPointsPerPart = 200000;
}  // namespace

std::vector<Eigen::Vector3f> randomSample(const PointCloud& cloud, const SamplingParams& p,
                                          const CancelToken& cancel, std::size_t* finiteCount,
                                          std::vector<std::uint32_t>* draws) {
  const auto& pts = cloud.points;
  const std::size_t n = pts.size();
  // Pass 1: each point's draw (see point_draw.h), whether it is finite, and
  // the histogram the cut is found from (counted here: one pass less). The
  // buffers are written whole, so they are not zero-filled first (4.5 MB a
  // run on a ZED cloud). Split over the worker threads, each part with its
  // own histogram, summed after (integer counts: exact in any order).
  const std::uint32_t seedMix = drawSeed(p.seed, 1);
  const std::unique_ptr<std::uint32_t[]> draw(new std::uint32_t[n]);
  const std::unique_ptr<std::uint8_t[]> ok(new std::uint8_t[n]);
  const int parts = partsFor(n, kPointsPerPart);
  std::vector<std::vector<std::uint32_t>> histograms(static_cast<std::size_t>(parts));
  std::vector<std::size_t> validIn(static_cast<std::size_t>(parts), 0);
  // Inside the parts, the buffers are reached through local pointers: a
  // byte store may alias anything whose address escaped into the lambda,
  // and the compiler would reload every captured pointer after each one.
  forEachPart(parts, [&](int part) {
    histograms[static_cast<std::size_t>(part)].assign(kDrawBins, 0);
    std::uint32_t* const histogram = histograms[static_cast<std::size_t>(part)].data();
    std::uint32_t* const drawOf = draw.get();
    std::uint8_t* const okOf = ok.get();
    const Eigen::Vector3f* const at = pts.data();
    const std::uint32_t mix = seedMix;
    const PartRange r = partRange(n, part, parts);
    std::size_t valid = 0;
    // Blocks that stay in L1: the draws in one vectorised loop, then the
    // histogram (a scatter, which would keep the first loop scalar).
    constexpr std::size_t kBlock = 4096;
    for (std::size_t b = r.begin; b < r.end; b += kBlock) {
      cancel.check();
      const std::size_t e = std::min(r.end, b + kBlock);
      drawPoints(at + b, e - b, mix, drawOf + b, okOf + b);
      for (std::size_t i = b; i < e; ++i) {
        histogram[drawOf[i] >> 16] += okOf[i];
        valid += okOf[i];
      }
    }
    validIn[static_cast<std::size_t>(part)] = valid;
  });
  std::vector<std::uint32_t>& histogram = histograms.front();
  for (std::size_t k = 1; k < histograms.size(); ++k)
    for (std::size_t b = 0; b < kDrawBins; ++b) histogram[b] += histograms[k][b];
  std::size_t valid = 0;
  for (std::size_t v : validIn) valid += v;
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
  // mispredict half the time. Over several parts, each first counts what it
  // keeps (the ties go to the first parts, as in one pass), then writes at
  // its offset; a part never writes past its own count.
  std::vector<std::size_t> quota(static_cast<std::size_t>(parts)), tiesOf(static_cast<std::size_t>(parts));
  if (parts == 1) {
    quota[0] = want, tiesOf[0] = cut.ties;
  } else {
    std::vector<std::size_t> below(static_cast<std::size_t>(parts)), equal(static_cast<std::size_t>(parts));
    forEachPart(parts, [&](int part) {
      const PartRange r = partRange(n, part, parts);
      const std::uint32_t* const drawOf = draw.get();
      const std::uint8_t* const okOf = ok.get();
      const std::uint32_t last = cut.last;
      std::size_t lt = 0, eq = 0;
      for (std::size_t i = r.begin; i < r.end; ++i) {
        lt += okOf[i] & (drawOf[i] < last);
        eq += okOf[i] & (drawOf[i] == last);
      }
      below[static_cast<std::size_t>(part)] = lt, equal[static_cast<std::size_t>(part)] = eq;
    });
    std::size_t ties = cut.ties;
    for (std::size_t k = 0; k < quota.size(); ++k) {
      tiesOf[k] = std::min(ties, equal[k]);
      ties -= tiesOf[k];
      quota[k] = below[k] + tiesOf[k];
    }
  }
  out.resize(want);
  std::vector<std::uint32_t> keptDraws(draws ? want : 0);
  forEachPart(parts, [&](int part) {
    std::size_t offset = 0;
    for (int k = 0; k < part; ++k) offset += quota[static_cast<std::size_t>(k)];
    const PartRange r = partRange(n, part, parts);
    Eigen::Vector3f* dst = out.data() + offset;
    std::uint32_t* dstDraw = draws ? keptDraws.data() + offset : nullptr;
    const std::size_t mine = quota[static_cast<std::size_t>(part)];
    const std::uint32_t* const drawOf = draw.get();
    const std::uint8_t* const okOf = ok.get();
    const Eigen::Vector3f* const at = pts.data();
    const std::uint32_t last = cut.last;
    std::size_t ties = tiesOf[static_cast<std::size_t>(part)], kept = 0;
    for (std::size_t i = r.begin; i < r.end && kept < mine; ++i) {
      if ((i & 0x3FFFF) == 0) cancel.check();
      std::size_t keep = okOf[i] & (drawOf[i] < last);
      if (okOf[i] && drawOf[i] == last && ties > 0) keep = 1, --ties;
      dst[kept] = at[i];
      if (dstDraw) dstDraw[kept] = drawOf[i];
      kept += keep;
    }
  });
  if (draws) *draws = std::move(keptDraws);
  return out;
}

}  // namespace orchard::trunks
