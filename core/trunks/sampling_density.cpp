#include "trunks/sampling_density.h"

#include <algorithm>
#include <cmath>

#include "framework/worker_threads.h"
#include "trunks/fast_math.h"
#include "trunks/point_draw.h"

namespace orchard::trunks {
namespace {

constexpr std::size_t kMaxSubset = 8000;
constexpr std::size_t kMinPerBin = 50;  // nearest-neighbour distances for a bin's area per point
constexpr float kBinM = 1.0f;
constexpr float kMaxRange = 100.0f;  // m: beyond, no trunk is looked for

// Points in (bearing, elevation) degrees, bucketed in square cells (counting
// sort), for nearest-neighbour queries by growing rings of cells.
class AngularGrid {
 public:
  AngularGrid(const std::vector<float>& b, const std::vector<float>& e) : b_(b), e_(e) {
    const auto [b0, b1] = std::minmax_element(b.begin(), b.end());
    const auto [e0, e1] = std::minmax_element(e.begin(), e.end());
    bMin_ = *b0;
    eMin_ = *e0;
    const double area = std::max(1e-6, double(*b1 - *b0) * double(*e1 - *e0));
    // About two points per cell where the points are spread evenly; never
    // more than 4 M cells.
    cell_ = static_cast<float>(std::max(std::sqrt(2 * area / b.size()), std::sqrt(area / 4e6)));
    cols_ = static_cast<int>((*b1 - bMin_) / cell_) + 1;
    rows_ = static_cast<int>((*e1 - eMin_) / cell_) + 1;
    start_.assign(static_cast<std::size_t>(cols_) * rows_ + 1, 0);
    for (std::size_t i = 0; i < b.size(); ++i) ++start_[cellOf(i) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(b.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < b.size(); ++i) order_[fill[cellOf(i)]++] = static_cast<std::uint32_t>(i);
  }

  // Distance to the nearest other point, searched up to maxRings cells away
  // (beyond that, maxRings cells: the spacing is then at least that).
  float nearest(std::size_t i, int maxRings) const {
    const int cc = col(b_[i]), cr = row(e_[i]);
    float best2 = INFINITY;
    for (int k = 0; k <= maxRings; ++k) {
      for (int r = cr - k; r <= cr + k; ++r) {
        if (r < 0 || r >= rows_) continue;
        const bool edgeRow = r == cr - k || r == cr + k;
        for (int c = cc - k; c <= cc + k; c += edgeRow ? 1 : 2 * k) {
          if (c >= 0 && c < cols_) scan(i, static_cast<std::size_t>(r) * cols_ + c, best2);
          if (k == 0) break;
        }
      }
      // Every point of ring k + 1 and beyond is at least k cells away.
      const float reach = k * cell_;
      if (best2 <= reach * reach) break;
    }
    return std::isfinite(best2) ? std::sqrt(best2) : maxRings * cell_;
  }

 private:
  int col(float b) const { return std::min(cols_ - 1, static_cast<int>((b - bMin_) / cell_)); }
  int row(float e) const { return std::min(rows_ - 1, static_cast<int>((e - eMin_) / cell_)); }
  std::size_t cellOf(std::size_t i) const { return static_cast<std::size_t>(row(e_[i])) * cols_ + col(b_[i]); }
  void scan(std::size_t i, std::size_t c, float& best2) const {
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const std::uint32_t j = order_[k];
      if (j == i) continue;
      const float db = b_[j] - b_[i], de = e_[j] - e_[i];
      best2 = std::min(best2, db * db + de * de);
    }
  }

  const std::vector<float>& b_;
  const std::vector<float>& e_;
  float bMin_ = 0, eMin_ = 0, cell_ = 1;
  int cols_ = 1, rows_ = 1;
  std::vector<std::uint32_t> start_, order_;
};

// The view's solid angle per point (deg^2), from the points' nearest-neighbour
// distances d. Each point owns pi d^2 on average in a Poisson process (d^2 is
// exponential with mean 1 / (pi rho)), and the mean over points, not the
// median, is the area per point where the density is uneven (surfaces seen
// obliquely crowd their points; a median would follow the crowded half).
// The top 5 % (isolated points: flying pixels, a surface's last points) are
// trimmed; an exponential's mean below its 95th percentile is 0.842 of its
// mean, which is corrected for.
double areaPerPoint(std::vector<float>& d) {
  const std::size_t keep = d.size() - d.size() / 20;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(keep - 1), d.end());
  double sum = 0;
  for (std::size_t i = 0; i < keep; ++i) sum += double(d[i]) * d[i];
  const double kTrimmedMean = (1 - 0.05 * (1 + std::log(20.0))) / 0.95;
  return M_PI * (sum / keep) / kTrimmedMean;
}

// The weighted L1 fit of log spacing by log max(camera, leaf / r). For a
// given leaf the best camera pitch is a weighted median of data values, and
// the leaf is either 0 or puts one bin exactly on leaf / r, so trying every
// bin's value for each finds the optimum (20 bins: 8,000 residuals).
void fitModel(SamplingDensity& s, const std::vector<float>& weight) {
  const std::size_t n = s.range.size();
  if (n == 0) return;
  std::vector<double> logA(n), leaves{0.0};
  for (std::size_t i = 0; i < n; ++i) {
    logA[i] = std::log(s.measuredDeg[i]);
    leaves.push_back(s.range[i] * s.measuredDeg[i]);
  }
  double best = INFINITY;
  for (double leaf : leaves)
    for (std::size_t c = 0; c < n; ++c) {
      const double camera = s.measuredDeg[c];
      double cost = 0;
      for (std::size_t i = 0; i < n; ++i)
        cost += weight[i] * std::fabs(logA[i] - std::log(std::max(camera, leaf / s.range[i])));
      if (cost < best - 1e-12) {
        best = cost;
        s.cameraDeg = camera;
        s.leafDegM = leaf;
      }
    }
}

}  // namespace

double SamplingDensity::sampleSpacingDeg(double r) const {
  if (!known()) return kReferenceSampleSpacingDeg;
  return std::max(cameraDeg, leafDegM / std::max(r, 0.1));
}

double SamplingDensity::inputSpacingDeg(double r) const {
  return sampleSpacingDeg(r) * std::sqrt(std::clamp(sampleFraction, 1e-6, 1.0));
}

float SamplingDensity::weight(double r) const {
  if (!known()) return 1.f;
  const double ratio = sampleSpacingDeg(r) / kReferenceSampleSpacingDeg;
  return static_cast<float>(std::clamp(ratio * ratio, 0.05, 100.0));
}

SamplingDensity measureSamplingDensity(const ExtractedGround& ground, double sensorHeight, double minHeight,
                                       double sampleFraction, const std::vector<std::uint32_t>* draws) {
  SamplingDensity out;
  out.sampleFraction = sampleFraction;
  const auto& range = ground.samplePolar.range;
  const auto& bearing = ground.samplePolar.bearing;
  const auto& height = ground.sampleHeight;
  // height > minHeight in float: the largest float not above minHeight
  // gives the same answer for every float height (a double compare per
  // point kept the loop from vectorising).
  float minH = static_cast<float>(minHeight);
  if (static_cast<double>(minH) > minHeight) minH = std::nextafter(minH, -INFINITY);
  const auto counted = [&](std::size_t i) {
    return (height[i] > minH) & (range[i] > 0.1f) & (range[i] < kMaxRange);
  };
  std::size_t above = 0;
  {
    const float* h = height.data();
    const float* r = range.data();
    const std::size_t n = height.size();
#pragma omp simd reduction(+ : above)
    for (std::size_t i = 0; i < n; ++i) above += (h[i] > minH) & (r[i] > 0.1f) & (r[i] < kMaxRange);
  }
  if (above < 4 * kMinPerBin) return out;
  // A random subset of about kMaxSubset points, chosen by a hash of each
  // point's position quantised to 1 mm (point_draw.h): the same points
  // whatever the cloud's order, though the plane (and so the ground-frame
  // coordinates) may differ in the last bits between two orders.
  // At most a quarter, so that even a lattice (a small organized cloud, a
  // voxel grid) is thinned into the random pattern the estimator assumes.
  const double keepFraction = std::min(0.25, static_cast<double>(kMaxSubset) / above);
  const bool drawn = draws && draws->size() == height.size();
  // The sample's draws are spread evenly below the largest of them.
  const double drawSpan = drawn ? double(*std::max_element(draws->begin(), draws->end())) + 1 : 4294967296.0;
  const std::uint32_t keepBelow = static_cast<std::uint32_t>(std::min(4294967295.0, keepFraction * drawSpan));
  const float maxR = kMaxRange;
  std::vector<std::vector<float>> binB(static_cast<std::size_t>(maxR / kBinM) + 1), binE(binB.size());
  std::size_t subset = 0;
  for (std::size_t i = 0; i < height.size(); ++i) {
    // The draw first: it keeps a few percent, so its branch is predictable;
    // about half the sample is above the ground, so the other's is not.
    if (drawn) {
      if ((*draws)[i] >= keepBelow || !counted(i)) continue;
    } else {
      if (!counted(i)) continue;
      const Eigen::Vector3f q(std::round(range[i] * 1000.f), std::round(bearing[i] * 1000.f),
                              std::round(height[i] * 1000.f));
      if (pointDraw(q, 0x5bd1e995u) >= keepBelow) continue;
    }
    const std::size_t k = static_cast<std::size_t>(range[i] / kBinM);
    binB[k].push_back(bearing[i]);
    binE[k].push_back(fastAtan2(static_cast<float>(height[i] - sensorHeight), range[i]) * 57.2957795f);
    ++subset;
  }
  const double subsetFraction = static_cast<double>(subset) / above;
  // Nearest neighbours in the whole view (a sensor sees one surface per
  // direction; a range bin's own points alone would make every surface that
  // straddles two bins look sparse along the cut).
  std::vector<float> allB, allE;
  std::vector<std::uint32_t> binOf;
  for (std::size_t k = 0; k < binB.size(); ++k) {
    allB.insert(allB.end(), binB[k].begin(), binB[k].end());
    allE.insert(allE.end(), binE[k].begin(), binE[k].end());
    binOf.insert(binOf.end(), binB[k].size(), static_cast<std::uint32_t>(k));
  }
  std::vector<std::vector<float>> bins(binB.size());
  if (!allB.empty()) {
    const AngularGrid grid(allB, allE);
    // The queries are independent: over the worker threads, into one array,
    // then binned in order.
    std::vector<float> nearest(allB.size());
    const int parts = partsFor(allB.size(), 2000);
    forEachPart(parts, [&](int part) {
      const PartRange r = partRange(allB.size(), part, parts);
      for (std::size_t i = r.begin; i < r.end; ++i) nearest[i] = grid.nearest(i, 6);
    });
    for (std::size_t i = 0; i < allB.size(); ++i) bins[binOf[i]].push_back(nearest[i]);
  }
  std::vector<float> weight;  // of each bin in the fit: its points, at most 1000
  for (std::size_t k = 0; k < bins.size(); ++k) {
    if (bins[k].size() < kMinPerBin) continue;
    const double area = areaPerPoint(bins[k]);
    out.range.push_back((static_cast<float>(k) + 0.5f) * kBinM);
    out.measuredDeg.push_back(static_cast<float>(std::sqrt(area * subsetFraction)));
    weight.push_back(static_cast<float>(std::min<std::size_t>(bins[k].size(), 1000)));
  }
  fitModel(out, weight);
  return out;
}

}  // namespace orchard::trunks
