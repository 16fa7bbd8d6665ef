#include "trunks/tree_selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace orchard::trunks {

ParamSpecList SelectionParams::specs() {
  return {
      ParamSpec::integer("k_o", "K_O - density square", 11, 1, 101, "px",
                         "Side of the square of M_D (pixels of I_N) summed into S_O around a "
                         "candidate (paper: 11)."),
      ParamSpec::real("t_o", "T_O - occupancy threshold", 200, 0, 100000, 5, "points",
                      "A candidate is a tree if its score S_O exceeds this (paper: 200)."),
      ParamSpec::choice("density_points", "Density map points", {"all", "above_ground"}, 1,
                        "Points of XYZ_S counted in M_D: all of them (paper), or only those above "
                        "T_p, so that dense near ground cannot make a tree of an empty shadow."),
      ParamSpec::real("range_exponent", "Range compensation", 1, 0, 3, 0.1, "",
                      "S_O is multiplied by (r / reference_range)^exponent: a trunk at range r "
                      "covers ~1/r as many sensor rows, so its raw S_O falls as 1/r. 0 = paper."),
      ParamSpec::real("reference_range", "Reference range", 5, 0.5, 50, 0.5, "m",
                      "Range at which the compensated score equals the raw S_O."),
      ParamSpec::real("merge_distance", "Merge distance", 0.4, 0, 5, 0.05, "m",
                      "Stuck coins closer than this (chained) are one concavity bottom, one "
                      "candidate."),
      ParamSpec::choice("position", "Reported position", {"shadow_edge", "trunk_centre"}, 1,
                        "shadow_edge: the concavity bottom itself (paper), which is the trunk's "
                        "front surface; trunk_centre: moved back by half the diameter estimated "
                        "from the shadow's width."),
  };
}

namespace {

struct Group {
  std::vector<int> members;
};

// Single-linkage groups of finals closer than mergeDistance in the ground plane.
std::vector<Group> groupFinals(const std::vector<CoinStep>& finals, const PolarGeometry& g, double dist) {
  const std::size_t n = finals.size();
  std::vector<float> xs(n), ys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = g.rangeCentre(finals[i].row);
    const double b = g.bearingCentreDeg(finals[i].col) * M_PI / 180;
    xs[i] = static_cast<float>(r * std::cos(b));
    ys[i] = static_cast<float>(r * std::sin(b));
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const float d2 = static_cast<float>(dist * dist);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const float dx = xs[i] - xs[j], dy = ys[i] - ys[j];
      if (dx * dx + dy * dy <= d2) parent[find(static_cast<int>(i))] = find(static_cast<int>(j));
    }
  std::vector<int> groupOf(n, -1);
  std::vector<Group> groups;
  for (std::size_t i = 0; i < n; ++i) {
    const int root = find(static_cast<int>(i));
    if (groupOf[root] < 0) {
      groupOf[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[groupOf[root]].members.push_back(static_cast<int>(i));
  }
  return groups;
}

// Width (pixels) of the empty run around col in a row.
int emptyRunWidth(const cv::Mat& occ, int row, int col) {
  if (row < 0 || row >= occ.rows || occ.at<std::uint8_t>(row, col)) return 0;
  const std::uint8_t* r = occ.ptr<std::uint8_t>(row);
  int a = col, b = col;
  while (a > 0 && !r[a - 1]) --a;
  while (b + 1 < occ.cols && !r[b + 1]) ++b;
  return b - a + 1;
}

}  // namespace

Selection selectTrees(const std::vector<CoinStep>& finals, const PolarImage& finest,
                      const ExtractedGround& ground, const SelectionParams& p,
                      const CancelToken& cancel) {
  const PolarGeometry& g = finest.geometry;
  Selection out;
  out.density = cv::Mat::zeros(g.rows, g.cols, CV_32F);
  const float invMu = static_cast<float>(1.0 / g.mu), invTheta = static_cast<float>(1.0 / g.thetaDeg);
  const float top = static_cast<float>(g.bearingMaxDeg), tp = static_cast<float>(p.tP);
  const float maxR = static_cast<float>(g.rows * g.mu);
  const bool aboveOnly = p.density == DensityPoints::AboveGround;
  for (std::size_t i = 0; i < ground.samplePolar.size(); ++i) {
    if ((i & 0x3FFFF) == 0) cancel.check();
    if (aboveOnly && !(ground.sampleHeight[i] > tp)) continue;
    const float range = ground.samplePolar.range[i];
    if (!(range < maxR)) continue;
    const int row = g.rows - 1 - static_cast<int>(range * invMu);
    const int col = static_cast<int>((top - ground.samplePolar.bearing[i]) * invTheta);
    if (row < 0 || col < 0 || col >= g.cols) continue;
    out.density.at<float>(row, col) += 1.f;
  }

  const int half = p.kO / 2;
  for (const Group& grp : groupFinals(finals, g, p.mergeDistance)) {
    // The bottom is the deepest (nearest) stuck row; its column the median of
    // the coins stuck there or one row above (a flat bottom holds several).
    int bottom = 0;
    for (int m : grp.members) bottom = std::max<int>(bottom, finals[m].row);
    std::vector<int> cols;
    for (int m : grp.members)
      if (finals[m].row >= bottom - 1) cols.push_back(finals[m].col);
    std::nth_element(cols.begin(), cols.begin() + cols.size() / 2, cols.end());
    const int col = cols[cols.size() / 2];

    TrunkDetection d;
    d.row = bottom;
    d.col = col;
    d.coins = static_cast<int>(grp.members.size());
    for (int r = std::max(0, bottom - half); r <= std::min(g.rows - 1, bottom + half); ++r)
      for (int c = std::max(0, col - half); c <= std::min(g.cols - 1, col + half); ++c)
        d.rawScore += out.density.at<float>(r, c);

    // Diameter from the shadow's angular width just behind the trunk: the median
    // over the rows up to ~0.3 m behind the bottom (the bottom row itself is
    // narrowed by the round front of the trunk).
    std::vector<int> widths;
    const int probeRows = std::max(1, static_cast<int>(std::lround(0.3 / g.mu)));
    for (int r = bottom; r > bottom - probeRows && r >= 0; --r) widths.push_back(emptyRunWidth(finest.occupied, r, col));
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    const double edgeRange = g.rangeNearEdge(bottom);
    const double alpha = widths[widths.size() / 2] * g.thetaDeg * M_PI / 180;
    d.diameter = std::clamp(2 * std::max(edgeRange, 0.1) * std::tan(alpha / 2), 0.03, 2.0);
    d.range = p.position == TrunkPosition::TrunkCentre ? edgeRange + d.diameter / 2 : g.rangeCentre(bottom);
    d.bearingDeg = g.bearingCentreDeg(col);
    d.score = d.rawScore * std::pow(std::max(d.range, 0.1) / p.referenceRange, p.rangeExponent);
    d.accepted = d.score > p.tO;
    const double b = d.bearingDeg * M_PI / 180;
    d.x = d.range * std::cos(b);
    d.y = d.range * std::sin(b);
    out.detections.push_back(d);
  }
  std::sort(out.detections.begin(), out.detections.end(),
            [](const TrunkDetection& a, const TrunkDetection& b) { return a.range < b.range; });
  return out;
}

}  // namespace orchard::trunks
