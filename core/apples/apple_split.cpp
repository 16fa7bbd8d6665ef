#include "apples/apple_split.h"

#include "apples/apple_clustering.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace orchard::apples {

const ParamBindings<SplitParams>& SplitParams::bindings() {
  const SplitParams s;
  static const auto bindings = ParamBindings<SplitParams>()
      .add(&SplitParams::dMax, ParamSpec::real("d_max", "D_max - oversized apple diameter", s.dMax, 0.02, 0.5, 0.005, "m",
                      "A cluster whose largest point-to-point distance reaches D_max is split with the "
                      "circular Hough transform (the paper gives no value)."))
      .add(&SplitParams::fruitMin, ParamSpec::real("fruit_min", "Smallest expected fruit diameter", s.fruitMin, 0.01, 0.3, 0.005, "m",
                      "Lower end of the Hough radius range, converted to pixels at the cluster's distance."))
      .add(&SplitParams::fruitMax, ParamSpec::real("fruit_max", "Largest expected fruit diameter", s.fruitMax, 0.01, 0.3, 0.005, "m",
                      "Upper end of the Hough radius range, converted to pixels at the cluster's distance."))
      .add(&SplitParams::houghVotes, ParamSpec::real("hough_votes", "Hough accumulator threshold", s.houghVotes, 0.05, 2, 0.05,
                      "x circumference", "Votes a circle centre needs, as a fraction of the circumference "
                      "(pixels) of the smallest expected circle."))
      .add(&SplitParams::houghDp, ParamSpec::real("hough_dp", "Hough accumulator resolution", s.houghDp, 1, 4, 0.5, "x pixel",
                      "Inverse accumulator resolution (OpenCV dp): 2 pools the votes of ragged cluster outlines."))
      .add(&SplitParams::separation, ParamSpec::real("hough_separation", "Circle separation", s.separation, 0, 1.5, 0.05, "x (r_i + r_j)",
                      "Two circles of one cluster are two apples only when their centres are at least this "
                      "fraction of the sum of their radii apart (touching fruits: 1)."))
      .add(&SplitParams::minCoverage, ParamSpec::real("min_coverage", "Circle coverage", s.minCoverage, 0, 1, 0.05, "",
                      "A Hough circle is kept when at least this fraction of its disc is covered by the "
                      "cluster."))
      .use(&SplitParams::minPiece, ClusteringParams::bindings(), &ClusteringParams::minSize);
  return bindings;
}

double maxPointDistance(const PointCloud& cloud, const IndexList& indices) {
  const std::size_t n = indices.size();
  if (n < 2) return 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) c += cloud.points[i].cast<double>();
  c /= static_cast<double>(n);
  struct Item {
    float r;
    Eigen::Vector3f p;
  };
  std::vector<Item> items(n);
  std::size_t outer = 0;  // the point farthest from the centroid
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f& p = cloud.points[indices[k]];
    items[k] = {static_cast<float>((p.cast<double>() - c).norm()), p};
    if (items[k].r > items[outer].r) outer = k;
  }
  // A lower bound first: the point farthest from the outermost one. Only
  // points with r_i + r_max above it can be in a longer pair: only that
  // outer shell is sorted. 0.1 mm of slack covers the rounding of r in float.
  const float rMax = items[outer].r;
  float best = 0;
  for (const Item& it : items) best = std::max(best, (it.p - items[outer].p).norm());
  const auto shellEnd = std::partition(items.begin(), items.end(), [&](const Item& it) { return it.r > best - rMax - 1e-4f; });
  std::sort(items.begin(), shellEnd, [](const Item& a, const Item& b) { return a.r > b.r; });
  const auto m = static_cast<std::size_t>(shellEnd - items.begin());
  // |p_i - p_j| <= r_i + r_j: once that bound cannot beat the best pair, no
  // later (closer to the centroid) point can either.
  for (std::size_t i = 0; i + 1 < m; ++i) {
    if (items[i].r + items[0].r <= best) break;
    for (std::size_t j = i + 1; j < m; ++j) {
      if (items[i].r + items[j].r <= best) break;
      best = std::max(best, (items[i].p - items[j].p).norm());
    }
  }
  return best;
}

namespace {

// Where a cluster's points fall in the image used for the Hough transform.
struct View {
  const CameraIntrinsics* k = nullptr;
  bool grid = false;  // organized cloud of the intrinsics' size: the pixel is the point's index
  std::uint32_t width = 0;
  static constexpr double kOrthoPx = 0.001;  // m per pixel without intrinsics

  cv::Point2d pixel(const PointCloud& cloud, std::uint32_t i) const {
    if (grid) return {static_cast<double>(i % width), static_cast<double>(i / width)};
    const Eigen::Vector3f& p = cloud.points[i];
    if (k) return {k->fx * p.x() / p.z() + k->cx, k->fy * p.y() / p.z() + k->cy};
    return {p.x() / kOrthoPx, p.y() / kOrthoPx};
  }
  // Pixels per metre of a fruit at depth z.
  double scale(double z) const { return k ? 0.5 * (k->fx + k->fy) / std::max(z, 0.05) : 1.0 / kOrthoPx; }
};

std::vector<AppleCluster> splitOne(const PointCloud& cloud, const IndexList& cluster, int clusterIndex,
                                   const SplitParams& p, const View& view, std::vector<HoughCircle>& circlesOut) {
  std::vector<cv::Point2d> px(cluster.size());
  std::vector<float> zs(cluster.size());
  for (std::size_t k = 0; k < cluster.size(); ++k) {
    px[k] = view.pixel(cloud, cluster[k]);
    zs[k] = cloud.points[cluster[k]].z();
  }
  std::nth_element(zs.begin(), zs.begin() + static_cast<long>(zs.size() / 2), zs.end());
  const double scale = view.scale(zs[zs.size() / 2]);
  const int rMin = std::max(3, static_cast<int>(std::floor(0.5 * p.fruitMin * scale)));
  const int rMax = std::max(rMin + 1, static_cast<int>(std::ceil(0.5 * p.fruitMax * scale)));
  double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
  for (const auto& q : px) u0 = std::min(u0, q.x), v0 = std::min(v0, q.y), u1 = std::max(u1, q.x), v1 = std::max(v1, q.y);
  const int margin = rMax + 4;
  const double ou = std::floor(u0) - margin, ov = std::floor(v0) - margin;
  const int w = static_cast<int>(std::ceil(u1 - ou)) + margin + 1, h = static_cast<int>(std::ceil(v1 - ov)) + margin + 1;
  if (w <= 0 || h <= 0 || w > 8000 || h > 8000 || static_cast<double>(w) * h > 2.5e7) return {};
  cv::Mat mask(h, w, CV_8U, cv::Scalar(0));
  for (const auto& q : px) mask.at<std::uint8_t>(static_cast<int>(std::lround(q.y - ov)), static_cast<int>(std::lround(q.x - ou))) = 255;
  const int closeSize = view.grid ? 3 : 5;
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {closeSize, closeSize}));
  cv::Mat smooth;
  cv::GaussianBlur(mask, smooth, cv::Size(0, 0), 2.0);
  std::vector<cv::Vec4f> found;
  const double votes = std::max(8.0, p.houghVotes * 2 * M_PI * rMin);
  cv::HoughCircles(smooth, found, cv::HOUGH_GRADIENT, p.houghDp, rMin, 100, votes, rMin, rMax);

  std::vector<HoughCircle> taken;
  for (const auto& c : found) {  // strongest first
    bool tooClose = false;
    for (const auto& t : taken) tooClose |= std::hypot(c[0] - t.u, c[1] - t.v) < p.separation * (c[2] + t.radius);
    if (tooClose) continue;
    int in = 0, all = 0;
    const int r = static_cast<int>(std::ceil(c[2]));
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        if (du * du + dv * dv > c[2] * c[2]) continue;
        const int uu = static_cast<int>(std::lround(c[0])) + du, vv = static_cast<int>(std::lround(c[1])) + dv;
        ++all;
        if (uu >= 0 && vv >= 0 && uu < w && vv < h && mask.at<std::uint8_t>(vv, uu)) ++in;
      }
    if (all == 0 || in < p.minCoverage * all) continue;
    taken.push_back({c[0], c[1], c[2], clusterIndex, static_cast<int>(c[3]), view.k != nullptr});
  }
  if (taken.size() < 2) return {};

  std::vector<AppleCluster> pieces(taken.size());
  for (std::size_t k = 0; k < cluster.size(); ++k) {
    int best = -1;
    double bestRatio = 1.25;
    for (std::size_t c = 0; c < taken.size(); ++c) {
      const double ratio = std::hypot(px[k].x - ou - taken[c].u, px[k].y - ov - taken[c].v) / taken[c].radius;
      if (ratio <= bestRatio) bestRatio = ratio, best = static_cast<int>(c);
    }
    if (best >= 0) pieces[static_cast<std::size_t>(best)].indices.push_back(cluster[k]);
  }
  std::vector<AppleCluster> out;
  for (std::size_t c = 0; c < taken.size(); ++c) {
    if (static_cast<int>(pieces[c].indices.size()) < p.minPiece) continue;
    HoughCircle circle = taken[c];
    circle.u += ou;
    circle.v += ov;
    pieces[c].parent = clusterIndex;
    pieces[c].circle = static_cast<int>(circlesOut.size());
    circlesOut.push_back(circle);
    out.push_back(std::move(pieces[c]));
  }
  return out;
}

}  // namespace

SplitResult splitClusters(const PointCloud& cloud, const std::vector<IndexList>& clusters, const SplitParams& p,
                          const CameraIntrinsics* k, const CancelToken& cancel) {
  View view;
  view.k = k;
  view.grid = k && cloud.isOrganized() && static_cast<int>(cloud.width) == k->width &&
              static_cast<int>(cloud.height) == k->height;
  view.width = cloud.width;
  SplitResult out;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    cancel.check();
    const double diameter = maxPointDistance(cloud, clusters[c]);
    out.diameters.push_back(diameter);
    std::vector<AppleCluster> pieces;
    if (diameter >= p.dMax) pieces = splitOne(cloud, clusters[c], static_cast<int>(c), p, view, out.circles);
    if (pieces.empty()) {
      AppleCluster whole;
      whole.indices = clusters[c];
      whole.parent = static_cast<int>(c);
      out.clusters.push_back(std::move(whole));
    }
    for (auto& piece : pieces) out.clusters.push_back(std::move(piece));
  }
  return out;
}

}  // namespace orchard::apples
