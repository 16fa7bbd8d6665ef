#include "synth/cloud_surfels.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace orchard::synth {

namespace {

// Sparse voxel grid over the points: cells sorted by key, points grouped by cell.
class VoxelGrid {
 public:
  VoxelGrid(const std::vector<Eigen::Vector3d>& pts, double h) : h_(h) {
    lo_ = pts[0];
    for (const auto& p : pts) lo_ = lo_.cwiseMin(p);
    const std::size_t n = pts.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = {keyOf(pts[i]), static_cast<std::uint32_t>(i)};
    std::sort(order.begin(), order.end());
    cellOfPoint_.resize(n);
    members_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (keys_.empty() || keys_.back() != order[i].first) {
        keys_.push_back(order[i].first);
        start_.push_back(static_cast<std::uint32_t>(i));
      }
      members_[i] = order[i].second;
      cellOfPoint_[order[i].second] = static_cast<std::uint32_t>(keys_.size() - 1);
    }
    start_.push_back(static_cast<std::uint32_t>(n));
  }
  std::size_t cells() const { return keys_.size(); }
  std::uint32_t cellOf(std::size_t point) const { return cellOfPoint_[point]; }
  // Points of a cell: members()[begin(c) .. begin(c + 1)).
  std::uint32_t begin(std::size_t c) const { return start_[c]; }
  const std::vector<std::uint32_t>& members() const { return members_; }
  const Eigen::Vector3d& origin() const { return lo_; }
  // Calls fn(cell) for the occupied cells of the 3x3x3 block around point p.
  template <typename Fn>
  void forBlock(const Eigen::Vector3d& p, Fn&& fn) const {
    const std::int64_t c[3] = {coord(p, 0), coord(p, 1), coord(p, 2)};
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::int64_t x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0) continue;
          const auto it = std::lower_bound(keys_.begin(), keys_.end(), pack(x, y, z));
          if (it != keys_.end() && *it == pack(x, y, z))
            fn(static_cast<std::size_t>(it - keys_.begin()));
        }
  }

 private:
  std::int64_t coord(const Eigen::Vector3d& p, int k) const {
    return static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / h_));
  }
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x & 0x1FFFFF) << 42 |
           static_cast<std::uint64_t>(y & 0x1FFFFF) << 21 | static_cast<std::uint64_t>(z & 0x1FFFFF);
  }
  std::uint64_t keyOf(const Eigen::Vector3d& p) const {
    return pack(coord(p, 0), coord(p, 1), coord(p, 2));
  }

  double h_;
  Eigen::Vector3d lo_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> start_, members_, cellOfPoint_;
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

Surfels estimateSurfels(const std::vector<Eigen::Vector3d>& pts) {
  Surfels s;
  const std::size_t n = pts.size();
  s.medianSpacing = 0.05;
  s.spacing.assign(n, static_cast<float>(s.medianSpacing));
  s.normal.assign(n, Eigen::Vector3f::Zero());
  if (n < 8) return s;
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d ext = (hi - lo).cwiseMax(1e-3);
  // Clouds of surfaces: area ~ the largest bounding-box face, spacing ~
  // sqrt(area / n); cells of twice that hold a few points each on average.
  const double area = std::max({ext.x() * ext.y(), ext.x() * ext.z(), ext.y() * ext.z()});
  const double h = std::clamp(2 * std::sqrt(area / static_cast<double>(n)), 0.005, 1.0);
  const VoxelGrid grid(pts, h);
  const auto& mem = grid.members();

  // Per-cell sums (relative to the grid origin, for precision), then per cell
  // the statistics of its 3x3x3 block: a count for the spacing, a covariance
  // for the normal.
  const std::size_t nc = grid.cells();
  std::vector<Eigen::Vector3d> sum(nc, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> sum2(nc, Eigen::Matrix3d::Zero());
  for (std::size_t c = 0; c < nc; ++c) {
    for (std::uint32_t k = grid.begin(c); k < grid.begin(c + 1); ++k) {
      const Eigen::Vector3d q = pts[mem[k]] - grid.origin();
      sum[c] += q;
      sum2[c] += q * q.transpose();
    }
  }
  std::vector<float> rawOfCell(nc);
  std::vector<Eigen::Vector3f> normalOfCell(nc, Eigen::Vector3f::Zero());
  for (std::size_t c = 0; c < nc; ++c) {
    std::uint32_t count = 0, occupied = 0;
    Eigen::Vector3d bs = Eigen::Vector3d::Zero();
    Eigen::Matrix3d bs2 = Eigen::Matrix3d::Zero();
    grid.forBlock(pts[mem[grid.begin(c)]], [&](std::size_t q) {
      ++occupied;
      count += grid.begin(q + 1) - grid.begin(q);
      bs += sum[q];
      bs2 += sum2[q];
    });
    // Areal spacing = sqrt(surface area / points), the area estimated as the
    // occupied cells of the block times h^2 (9 h^2 for one flat surface). Not the
    // nearest-neighbour distance: laser scans sample along lines, neighbours
    // close along a line and far between lines, and the splats must close the
    // gaps between lines. Counting occupied cells rather than assuming one
    // surface keeps junctions (a trunk or wall meeting the ground) from pooling
    // two surfaces' points into one too-dense estimate, which would leave holes
    // in the occluder right at its base.
    rawOfCell[c] = static_cast<float>(h * std::sqrt(static_cast<double>(occupied) / count));
    if (count < 6) continue;
    const Eigen::Vector3d mean = bs / count;
    const Eigen::Matrix3d cov = bs2 / count - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    // Flat: thin across (smallest < middle / 4, loose enough for bark and
    // litter under scan noise) and not a line (middle not tiny).
    if (ev[0] < 0.25 * ev[1] && ev[1] > 0.02 * ev[2])
      normalOfCell[c] = eig.eigenvectors().col(0).cast<float>();
  }

  std::vector<double> perPoint(n);
  for (std::size_t i = 0; i < n; ++i) perPoint[i] = rawOfCell[grid.cellOf(i)];
  s.medianSpacing = std::max(median(perPoint), 1e-4);
  // Clamp around the typical spacing: a lone point's block claims a huge
  // spacing (its splat would blot out the view), and piles of duplicated points
  // one so small that their splats would leave holes.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = grid.cellOf(i);
    s.spacing[i] =
        static_cast<float>(std::clamp<double>(rawOfCell[c], 0.2 * s.medianSpacing, 4 * s.medianSpacing));
    s.normal[i] = normalOfCell[c];
  }
  return s;
}

}  // namespace orchard::synth
