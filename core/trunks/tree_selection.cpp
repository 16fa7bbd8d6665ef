#include "trunks/tree_selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "framework/worker_threads.h"
#include "trunks/trunk_rise.h"

namespace orchard::trunks {

const ParamBindings<SelectionParams>& SelectionParams::bindings() {
  static const auto bindings = ParamBindings<SelectionParams>()
      .add(&SelectionParams::kO, ParamSpec::integer("k_o", "K_O - density square", 11, 1, 101, "px",
                         "Side of the square of M_D (pixels of I_N) summed into S_O around a "
                         "candidate (paper: 11)."))
      .add(&SelectionParams::tO, ParamSpec::real("t_o", "T_O - occupancy threshold", 200, 0, 100000, 5, "points",
                      "A candidate is a tree if its score S_O exceeds this (paper: 200)."))
      .add(&SelectionParams::density, ParamSpec::choice("density_points", "Density map points", {"all", "above_ground"}, 1,
                        "Points of XYZ_S counted in M_D: all of them (paper), or only those above "
                        "T_p, so that dense near ground cannot make a tree of an empty shadow."))
      .add(&SelectionParams::rangeExponent, ParamSpec::real("range_exponent", "Range compensation", 1, 0, 3, 0.1, "",
                      "S_O is multiplied by (r / reference_range)^exponent: a trunk at range r "
                      "covers ~1/r as many sensor rows, so its raw S_O falls as 1/r. 0 = paper."))
      .add(&SelectionParams::referenceRange, ParamSpec::real("reference_range", "Reference range", 5, 0.5, 50, 0.5, "m",
                      "Range at which the compensated score equals the raw S_O."))
      .add(&SelectionParams::mergeDistance, ParamSpec::real("merge_distance", "Merge distance", 0.4, 0, 5, 0.05, "m",
                      "Stuck coins closer than this (chained) are one concavity bottom, one "
                      "candidate."))
      .add(&SelectionParams::position, ParamSpec::choice("position", "Reported position", {"shadow_edge", "trunk_centre"}, 1,
                        "shadow_edge: the concavity bottom itself (paper); trunk_centre: the centre "
                        "of the trunk found among the trunk-zone points near the bottom."))
      .add(&SelectionParams::maxDiameter, ParamSpec::real("max_diameter", "Maximum trunk diameter", 1.0, 0.05, 10, 0.05, "m",
                      "A candidate whose estimated diameter is larger is not a trunk (a harvest "
                      "bin, a wall of grass)."))
      .add(&SelectionParams::minDiameter, ParamSpec::real("min_diameter", "Minimum trunk diameter", 0.08, 0, 1, 0.01, "m",
                      "A candidate whose estimated diameter is smaller is not a trunk (a stripe "
                      "of flying pixels, a single branch)."))
      .add(&SelectionParams::trunkZoneLow, ParamSpec::real("trunk_zone_low", "Trunk zone bottom", 0.55, 0, 5, 0.05, "m",
                      "Lowest height of the points used to locate the trunk (above grass)."))
      .add(&SelectionParams::trunkZoneHigh, ParamSpec::real("trunk_zone_high", "Trunk zone top", 0.85, 0.1, 10, 0.05, "m",
                      "Highest height of the points used to locate the trunk (below the canopy)."))
      .add(&SelectionParams::refineWindow, ParamSpec::real("refine_window", "Trunk search depth", 3, 0.1, 10, 0.1, "m",
                      "Trunks are searched from 1 m before the concavity bottom to this far behind "
                      "it (tall grass can hide a trunk's foot)."))
      .add(&SelectionParams::rise, ParamSpec::real("trunk_rise", "Rise above the trunk zone", 0.6, 0, 5, 0.05, "m",
                      "A trunk goes on above the trunk zone: points within 0.5 m of it from 0.15 m above "
                      "the zone to this much higher must weigh at least a quarter of its zone points "
                      "(shrubs and stumps end below). 0 = off (paper)."))
      .use(&SelectionParams::tP, GroundExtractParams::bindings(), &GroundExtractParams::tP);
  return bindings;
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


double percentile(std::vector<float>& v, double q) {
  const std::size_t k = static_cast<std::size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void setPosition(TrunkDetection& d, double range, double bearingDeg, const PolarGeometry& g) {
  d.range = range;
  d.bearingDeg = bearingDeg;
  const double b = bearingDeg * M_PI / 180;
  d.x = range * std::cos(b);
  d.y = range * std::sin(b);
  d.row = std::clamp(g.rowOfRange(range), 0, g.rows - 1);
  d.col = std::clamp(g.colOfBearing(bearingDeg), 0, g.cols - 1);
}

// The paper's candidate: the bottom of the concavity, with a diameter from the
// shadow's angular width just behind it (median over ~0.3 m of rows; the bottom
// row itself is narrowed by the round front of the trunk).
TrunkDetection bottomCandidate(int bottom, int col, const PolarImage& finest, const SelectionParams& p) {
  const PolarGeometry& g = finest.geometry;
  TrunkDetection d;
  std::vector<int> widths;
  const int probeRows = std::max(1, static_cast<int>(std::lround(0.3 / g.mu)));
  for (int r = bottom; r > bottom - probeRows && r >= 0; --r) widths.push_back(emptyRunWidth(finest.occupied, r, col));
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  const double edgeRange = g.rangeNearEdge(bottom);
  const double alpha = widths[widths.size() / 2] * g.thetaDeg * M_PI / 180;
  d.diameter = std::clamp(2 * std::max(edgeRange, 0.1) * std::tan(alpha / 2), 0.03, 2.0);
  setPosition(d, p.position == TrunkPosition::TrunkCentre ? edgeRange + d.diameter / 2 : g.rangeCentre(bottom),
              g.bearingCentreDeg(col), g);
  d.row = bottom;
  d.col = col;
  return d;
}

// The points of XYZ_S in the trunk zone [lo, hi] and, when above is given,
// in a band over it [aboveLo, aboveHi] (aboveLo >= hi), in one pass.
ZonePoints bandPoints(const ExtractedGround& ground, const SamplingDensity& sampling, double lo, double hi,
                      ZonePoints* above = nullptr, double aboveLo = 0, double aboveHi = 0) {
  ZonePoints z;
  z.sampling = &sampling;
  z.low = static_cast<float>(lo);
  z.high = static_cast<float>(hi);
  if (above) {
    above->sampling = &sampling;
    above->low = static_cast<float>(aboveLo);
    above->high = static_cast<float>(aboveHi);
  }
  const auto add = [&](ZonePoints& to, std::size_t i, float h) {
    to.range.push_back(ground.samplePolar.range[i]);
    to.bearing.push_back(ground.samplePolar.bearing[i]);
    to.height.push_back(h);
    to.weight.push_back(sampling.weight(ground.samplePolar.range[i]));
  };
  const float* height = ground.sampleHeight.data();
  const std::size_t n = ground.sampleHeight.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float h = height[i];
    if (h > lo && h < hi) add(z, i, h);
    else if (above && h > aboveLo && h < aboveHi) add(*above, i, h);
  }
  return z;
}

// What stage 6 looks for trunks in: the trunk zone's points, and what
// stands above it (trunk_rise.h).
struct TrunkEvidence {
  ZonePoints zone;
  RiseEvidence rise;
};

// Trunk-like clusters of a band's points in a search region: points binned in
// 0.25 deg x 0.2 m cells, cells with 2+ points joined 8-connectedly; each
// cluster of 20+ points gives a trunk estimate (see trunksInShadow). Points
// count for their weights; where the cloud samples more coarsely than
// 0.25 deg / 2.2 (the reference camera's sample) the bins widen with it, so a
// trunk's points stay connected.
std::vector<TrunkDetection> clustersInRegion(const TrunkDetection& seed, const TrunkEvidence& ev, double seedLo,
                                             double seedHi, double rLo, double rHi, const PolarGeometry& g,
                                             const SelectionParams& p) {
  const ZonePoints& zone = ev.zone;
  constexpr double kBinM = 0.2;
  const double spacing = zone.sampling && zone.sampling->known()
                             ? zone.sampling->sampleSpacingDeg(std::max(rLo, 0.5))  // nearest: the coarsest
                             : 0.0;
  const double kBinDeg = std::max(0.25, 2.2 * spacing);
  // Clusters start in the shadow's bearing band but are completed beyond it,
  // by up to 20 cm (at most 2 deg): a band cut from the coins' columns may
  // clip a trunk's side, and a clipped trunk is narrower and off centre; the
  // coins' columns vary with the polar image's details (its field-of-view
  // wall, its holes), the whole trunk does not. Not further: beyond, grass
  // and the next trunk would join it.
  const double margin = std::min(2.0, std::atan2(0.2, std::max(rLo, 0.5)) * 180 / M_PI);
  const double bLo = seedLo - margin, bHi = seedHi + margin;
  const int nb = std::max(1, static_cast<int>(std::ceil((bHi - bLo) / kBinDeg)));
  const int nr = std::max(1, static_cast<int>(std::ceil((rHi - rLo) / kBinM)));
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(nb * nr));
  std::vector<float> cellWeight(cells.size(), 0.f);
  for (std::size_t i = 0; i < zone.range.size(); ++i) {
    const double r = zone.range[i], b = zone.bearing[i];
    if (r <= rLo || r >= rHi || b <= bLo || b >= bHi) continue;
    const int ib = std::min(nb - 1, static_cast<int>((b - bLo) / kBinDeg));
    const int ir = std::min(nr - 1, static_cast<int>((r - rLo) / kBinM));
    cells[static_cast<std::size_t>(ir * nb + ib)].push_back(static_cast<int>(i));
    cellWeight[static_cast<std::size_t>(ir * nb + ib)] += zone.weight[i];
  }
  // "2+ points", in the reference camera's points (a little under 2, so that
  // two points of weight 1 pass however the weights were rounded).
  const auto dense = [&](std::size_t c) { return cellWeight[c] >= 1.99f; };
  std::vector<int> label(cells.size(), -1);
  std::vector<TrunkDetection> out;
  for (std::size_t start = 0; start < cells.size(); ++start) {
    if (label[start] >= 0 || !dense(start)) continue;
    const double startBearing = bLo + (static_cast<double>(start % static_cast<std::size_t>(nb)) + 0.5) * kBinDeg;
    if (startBearing < seedLo || startBearing > seedHi) continue;
    std::vector<std::size_t> stack{start}, members;
    label[start] = static_cast<int>(out.size());
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      members.push_back(c);
      const int cr = static_cast<int>(c) / nb, cb = static_cast<int>(c) % nb;
      for (int dr = -1; dr <= 1; ++dr)
        for (int db = -1; db <= 1; ++db) {
          const int r = cr + dr, b = cb + db;
          if (r < 0 || r >= nr || b < 0 || b >= nb) continue;
          const std::size_t n = static_cast<std::size_t>(r * nb + b);
          if (label[n] >= 0 || !dense(n)) continue;
          label[n] = label[start];
          stack.push_back(n);
        }
    }
    std::vector<float> rs, bs;
    float total = 0, upper = 0;  // weights, and those of the top 5 cm of the band
    const float upperFrom = zone.high - 0.05f;
    for (std::size_t c : members)
      for (int i : cells[c]) {
        rs.push_back(zone.range[i]);
        bs.push_back(zone.bearing[i]);
        total += zone.weight[i];
        upper += zone.height[i] > upperFrom ? zone.weight[i] : 0.f;
      }
    // A trunk rises through the whole band up to the canopy; a bin, a crate or
    // a stump ends inside it (its top points are few: 3 % of a uniform spread
    // over a 0.3 m band would be 17 %).
    // In the cluster's average points: the same test as on raw counts.
    const double upperPoints = upper / (total / static_cast<double>(rs.size()));
    if (total < 19.99f || upperPoints < static_cast<double>(rs.size() * 3 / 100) + 1 - 1e-3) {
      out.push_back(seed);
      out.back().coins = -1;  // placeholder keeps labels aligned; dropped below
      continue;
    }
    double front = percentile(rs, 0.5);
    for (int it = 0; it < 3; ++it) {  // re-centre: noise spreads the points in range
      std::vector<float> win;
      for (float r : rs)
        if (std::fabs(r - front) < 1.0) win.push_back(r);
      if (win.size() < 10) break;
      front = percentile(win, 0.5);
    }
    TrunkDetection t = seed;
    // A cluster reaching the side of the image is a trunk cut by the border:
    // its centre and diameter cannot be measured, so it locates nothing.
    const double bMax = g.bearingMaxDeg, bMin = g.bearingMaxDeg - g.cols * g.thetaDeg;
    const double edge = 0.5 + g.thetaDeg;
    const auto [lo, hi] = std::minmax_element(bs.begin(), bs.end());
    t.trunkPoints = *hi > bMax - edge || *lo < bMin + edge ? 0 : static_cast<int>(rs.size());
    const double centre = percentile(bs, 0.5);
    const double spreadDeg = (percentile(bs, 0.9) - percentile(bs, 0.1)) / 0.8;
    t.diameter = front * spreadDeg * M_PI / 180;
    setPosition(t, front + (M_PI / 4) * t.diameter / 2, centre, g);
    t.riseShare = riseShareOf(t, total, ev.rise, g, p);
    out.push_back(t);
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const TrunkDetection& d) { return d.coins < 0; }), out.end());
  return out;
}

// Finds the trunks standing in a candidate's shadow (see the header). The
// search region is the shadow's bearing band, from a little before the bottom
// (stereo noise scatters a trunk's points in range by up to a metre at 15 m)
// to refineWindow behind it (tall grass can hide a trunk's foot, so the bottom
// may be the grass's front edge). Clusters are sought in the trunk zone (above
// grass, below the canopy), where only a trunk stands. Returns the candidate
// unchanged when the band holds no cluster: with no bare trunk below a canopy
// it is not a tree (crates, rocks, grass).
std::vector<TrunkDetection> trunksInShadow(const TrunkDetection& d, int colLeft, int colRight,
                                           const PolarImage& finest, const TrunkEvidence& ev,
                                           const SelectionParams& p) {
  const PolarGeometry& g = finest.geometry;
  // Bearing band: the columns where the bottom's coins stuck (a wide, flat
  // bottom, such as the front of a grass patch, may hide several trunks),
  // widened by the shadow's half width half a metre behind the bottom; at
  // least 1 deg, at most 6 deg on each side.
  const int probe = std::max(0, d.row - static_cast<int>(std::lround(0.5 / g.mu)));
  const double widen = std::clamp(0.5 * emptyRunWidth(finest.occupied, probe, d.col) * g.thetaDeg + 0.5, 1.0, 6.0);
  const double rBottom = g.rangeNearEdge(d.row);
  const double ahead = 0.3 + 0.05 * rBottom;
  const double bLo = g.bearingCentreDeg(colRight) - widen, bHi = g.bearingCentreDeg(colLeft) + widen;
  auto found = clustersInRegion(d, ev, bLo, bHi, rBottom - ahead, rBottom + p.refineWindow, g, p);
  if (found.empty()) found.push_back(d);  // no bare trunk: kept for display, never accepted
  return found;
}

std::vector<TrunkDetection> candidatesFromGroup(const Group& grp, const std::vector<CoinStep>& finals,
                                                const PolarImage& finest, const TrunkEvidence& ev,
                                                const SelectionParams& p) {
  // The bottom is the deepest (nearest) stuck row; its column the median of
  // the coins stuck there or one row above (a flat bottom holds several).
  int bottom = 0;
  for (int m : grp.members) bottom = std::max<int>(bottom, finals[m].row);
  std::vector<int> cols;
  for (int m : grp.members)
    if (finals[m].row >= bottom - 1) cols.push_back(finals[m].col);
  std::nth_element(cols.begin(), cols.begin() + cols.size() / 2, cols.end());
  TrunkDetection d = bottomCandidate(bottom, cols[cols.size() / 2], finest, p);
  d.coins = static_cast<int>(grp.members.size());
  int left = finals[grp.members[0]].col, right = left;
  for (int m : grp.members) {
    left = std::min<int>(left, finals[m].col);
    right = std::max<int>(right, finals[m].col);
  }
  if (p.position == TrunkPosition::TrunkCentre) return trunksInShadow(d, left, right, finest, ev, p);
  return {d};
}

// S_O over the K_O square around each candidate, range compensation, the T_O
// test; then candidates on the same trunk (closer than mergeDistance) merge
// into the best scored.
void scoreAndMerge(Selection& out, const PolarGeometry& g, const SelectionParams& p) {
  const int half = p.kO / 2;
  for (auto& d : out.detections) {
    d.rawScore = 0;
    for (int r = std::max(0, d.row - half); r <= std::min(g.rows - 1, d.row + half); ++r)
      for (int c = std::max(0, d.col - half); c <= std::min(g.cols - 1, d.col + half); ++c)
        d.rawScore += out.density.at<float>(r, c);
    d.score = d.rawScore * std::pow(std::max(d.range, 0.1) / p.referenceRange, p.rangeExponent);
    d.rejectedBy = d.score > p.tO ? 0 : kRejectedScore;
    if (p.position == TrunkPosition::TrunkCentre) {
      if (d.trunkPoints <= 0) d.rejectedBy |= kRejectedNoTrunk;
      if (!(d.diameter >= p.minDiameter)) d.rejectedBy |= kRejectedThin;  // a NaN diameter too
      if (d.diameter > p.maxDiameter) d.rejectedBy |= kRejectedThick;
      if (d.riseShare >= 0 && d.riseShare < kMinRiseShare) d.rejectedBy |= kRejectedNothingAbove;
    }
    d.accepted = d.rejectedBy == 0;
  }
  if (p.position != TrunkPosition::TrunkCentre) return;
  // Accepted candidates win over rejected ones (a stripe of flying pixels next
  // to a trunk must not absorb the trunk), then the higher score.
  std::sort(out.detections.begin(), out.detections.end(), [](const TrunkDetection& a, const TrunkDetection& b) {
    return a.accepted != b.accepted ? a.accepted : a.score > b.score;
  });
  std::vector<TrunkDetection> kept;
  for (const auto& d : out.detections) {
    auto same = std::find_if(kept.begin(), kept.end(), [&](const TrunkDetection& k) {
      return std::hypot(k.x - d.x, k.y - d.y) < p.mergeDistance;
    });
    if (same == kept.end()) kept.push_back(d);
    else same->coins += d.coins;
  }
  out.detections.swap(kept);
}

}  // namespace

Selection selectTrees(const std::vector<CoinStep>& finals, const PolarImage& finest,
                      const ExtractedGround& ground, const SamplingDensity& sampling, const SelectionParams& p,
                      const CancelToken& cancel) {
  const PolarGeometry& g = finest.geometry;
  Selection out;
  out.density = cv::Mat::zeros(g.rows, g.cols, CV_32F);
  const float invMu = static_cast<float>(1.0 / g.mu), invTheta = static_cast<float>(1.0 / g.thetaDeg);
  const float top = static_cast<float>(g.bearingMaxDeg);
  const float maxR = static_cast<float>(g.rows * g.mu);
  const bool aboveOnly = p.density == DensityPoints::AboveGround;
  const float minHeight = static_cast<float>(p.tP);
  // A point's weight by its row of M_D (0.05 m of range: the weight's own
  // variation over a row is below 1 %), not per point.
  std::vector<float> rowWeight(static_cast<std::size_t>(g.rows));
  for (int r = 0; r < g.rows; ++r) rowWeight[static_cast<std::size_t>(r)] = sampling.weight(g.rangeCentre(r));
  TrunkEvidence ev;
  const bool located = p.position == TrunkPosition::TrunkCentre;
  const bool rise = located && p.rise > 0;
  if (rise) ev.rise.start(g, ground.sensorHeight);
  for (std::size_t i = 0; i < ground.samplePolar.size(); ++i) {
    if ((i & 0x3FFFF) == 0) cancel.check();
    if (aboveOnly && !(ground.sampleHeight[i] > minHeight)) continue;
    const float range = ground.samplePolar.range[i];
    if (!(range < maxR)) continue;
    const int row = g.rows - 1 - static_cast<int>(range * invMu);
    const int col = static_cast<int>((top - ground.samplePolar.bearing[i]) * invTheta);
    if (row < 0 || col < 0 || col >= g.cols) continue;
    out.density.at<float>(row, col) += rowWeight[static_cast<std::size_t>(row)];
    if (rise) ev.rise.see(col, ground.sampleHeight[i], range);
  }

  // The trunk zone: above tall grass, below the canopy; and the band above it.
  if (located)
    ev.zone = bandPoints(ground, sampling, p.trunkZoneLow, p.trunkZoneHigh, rise ? &ev.rise.above : nullptr,
                         p.trunkZoneHigh + kRiseGap, p.trunkZoneHigh + kRiseGap + p.rise);
  if (rise) ev.rise.bucket(g);
  // Each group's trunks are found on their own (each scans the zone's
  // points): over the worker threads, then concatenated in group order.
  const std::vector<Group> groups = groupFinals(finals, g, p.mergeDistance);
  std::vector<std::vector<TrunkDetection>> found(groups.size());
  const int parts = partsFor(groups.size(), 4);
  forEachPart(parts, [&](int part) {
    const PartRange r = partRange(groups.size(), part, parts);
    for (std::size_t k = r.begin; k < r.end; ++k) {
      cancel.check();
      found[k] = candidatesFromGroup(groups[k], finals, finest, ev, p);
    }
  });
  for (auto& f : found) out.detections.insert(out.detections.end(), f.begin(), f.end());
  scoreAndMerge(out, g, p);
  std::sort(out.detections.begin(), out.detections.end(),
            [](const TrunkDetection& a, const TrunkDetection& b) { return a.range < b.range; });
  return out;
}

}  // namespace orchard::trunks
