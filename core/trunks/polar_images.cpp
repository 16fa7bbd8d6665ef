#include "trunks/polar_images.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "framework/errors.h"
#include "framework/simd_clones.h"
#include "framework/worker_threads.h"

namespace orchard::trunks {

const ParamBindings<PolarParams>& PolarParams::bindings() {
  static const auto bindings = ParamBindings<PolarParams>()
      .add(&PolarParams::maxRange, ParamSpec::real("max_range", "Maximum range", 20, 2, 100, 0.5, "m",
                      "Ground points farther than this are left out of the polar images."))
      .add(&PolarParams::levels, ParamSpec::integer("levels", "N - number of polar images", 2, 1, 4, "",
                         "Polar images from coarse (mu_1, theta_1) to fine (mu_N, theta_N); "
                         "intermediate ones step geometrically (paper: 2)."))
      .add(&PolarParams::muCoarse, ParamSpec::real("mu_1", "mu_1 - coarse range step", 0.5, 0.05, 5, 0.05, "m",
                      "Range covered by one row of I_1 (paper: 0.5 m)."))
      .add(&PolarParams::thetaCoarse, ParamSpec::real("theta_1", "theta_1 - coarse bearing step", 1.0, 0.05, 10, 0.05, "deg",
                      "Bearing covered by one column of I_1 (paper: 1 deg)."))
      .add(&PolarParams::muFine, ParamSpec::real("mu_n", "mu_N - fine range step", 0.05, 0.005, 5, 0.005, "m",
                      "Range covered by one row of I_N (paper: 0.05 m)."))
      .add(&PolarParams::thetaFine, ParamSpec::real("theta_n", "theta_N - fine bearing step", 0.1, 0.01, 10, 0.01, "deg",
                      "Bearing covered by one column of I_N (paper: 0.1 deg)."))
      .add(&PolarParams::holeAngle, ParamSpec::real("hole_angle", "Radial hole tolerance", 0.003, 0, 0.05, 0.0005, "rad",
                      "Fill radial gaps enclosed by ground and shorter than hole_angle * r^2 / h "
                      "(h: sensor height), where sparse far ground leaves empty rows. 0 = the "
                      "paper's literal images."))
      .add(&PolarParams::lateralFillDeg, ParamSpec::real("lateral_fill", "Lateral hole tolerance", 0.15, 0, 2, 0.05, "deg",
                      "Fill gaps across bearing up to this wide (stereo dropouts). 0 = off."))
      .add(&PolarParams::fovWall, ParamSpec::boolean("fov_wall", "Wall off the field of view", true,
                         "Treat the bearings outside the sensor's view at each range as shape, so "
                         "that shadows near the side of the view are not open to the border (paper: "
                         "off)."))
      .add(&PolarParams::sensorReach, ParamSpec::boolean("sensor_reach", "End at the sensor's reach", true,
                         "Where the cloud's ground ends before max_range (a sensor's range limit: "
                         "10 m for a D435, 5.5 m for an Azure Kinect), end the polar images there, so "
                         "that the shadows reaching the limit open to the top, where the coins drop "
                         "(paper: off, the images always reach max_range)."));
  return bindings;
}

double groundReach(const PolarPoints& ground, double maxRange, double muCoarse) {
  const std::size_t bands = static_cast<std::size_t>(std::ceil(maxRange / muCoarse - 1e-9));
  if (bands == 0) return maxRange;
  std::vector<std::size_t> count(bands, 0);
  const float rmax = static_cast<float>(maxRange), inv = static_cast<float>(1.0 / muCoarse);
  std::size_t total = 0;
  for (std::size_t k = 0; k < ground.size(); ++k) {
    const float r = ground.range[k];
    if (!(r < rmax) || r < 0) continue;
    ++count[std::min(bands - 1, static_cast<std::size_t>(r * inv))];
    ++total;
  }
  const std::size_t enough = std::max<std::size_t>(3, total / 10000);
  std::size_t last = bands;
  while (last > 0 && count[last - 1] < enough) --last;
  if (last == 0) return maxRange;  // too few points to say
  return std::min(maxRange, static_cast<double>(last) * muCoarse);
}

void levelResolution(const PolarParams& p, int i, double& mu, double& thetaDeg) {
  if (p.levels <= 1 || i == 0) {
    mu = p.muCoarse;
    thetaDeg = p.thetaCoarse;
    return;
  }
  const double t = static_cast<double>(i) / (p.levels - 1);
  mu = p.muCoarse * std::pow(p.muFine / p.muCoarse, t);
  thetaDeg = p.thetaCoarse * std::pow(p.thetaFine / p.thetaCoarse, t);
}

namespace {

// Row r of the radial hole filling, decided for every column at once
// (vectorised): from[c] = the first row of the gap that row r's shape pixel
// closes in column c (its previous shape row + 1), or -1; last[c] moves to r
// where row r is shape. Returns whether any gap is closed.
ORCHARD_AVX2_CLONES
int gapsClosedAt(const std::uint8_t* row, int cols, int r, int maxGap, int* last, int* from) {
  int any = 0;
#pragma omp simd reduction(| : any)
  for (int c = 0; c < cols; ++c) {
    const int l = last[c], gap = r - l - 1, shape = row[c] != 0;
    const int closes = shape & (l >= 0) & (gap > 0) & (gap <= maxGap);
    from[c] = closes ? l + 1 : -1;
    any |= closes;
    last[c] = shape ? r : l;
  }
  return any;
}

}  // namespace

int fillHoles(cv::Mat& occ, const PolarGeometry& g, double h, const PolarParams& p, const SamplingDensity* sampling) {
  int filled = 0;
  const bool adapt = sampling && sampling->known();
  // The input's angular spacing at a row's range, radians (0: not known).
  const auto spacingRad = [&](double range) {
    return adapt ? kSpacingsFilled * sampling->inputSpacingDeg(range) * M_PI / 180 : 0.0;
  };
  if ((p.holeAngle > 0 || adapt) && h > 0) {
    // Row-major scan (cache friendly) keeping, per column, the last shape row.
    // Each row is decided in one branch-free pass (which columns close a
    // short gap, from where), then filled: a branch per pixel on a ragged
    // far field mispredicted about every other pixel.
    const int cols = occ.cols;
    std::vector<int> last(static_cast<std::size_t>(cols), -1), from(static_cast<std::size_t>(cols), -1);
    int* const lastP = last.data();
    int* const fromP = from.data();
    for (int r = 0; r < occ.rows; ++r) {
      const double range = g.rangeNearEdge(r);
      // Rows of a camera at height h meet the ground about r^2 * dphi / h apart.
      const double angle = std::max(p.holeAngle, spacingRad(range));
      const int maxGap = static_cast<int>(angle / h * range * range / g.mu + 1e-9);
      const std::uint8_t* row = occ.ptr<std::uint8_t>(r);
      const int any = gapsClosedAt(row, cols, r, maxGap, lastP, fromP);
      if (!any) continue;
      for (int c = 0; c < cols; ++c) {
        if (fromP[c] < 0) continue;
        for (int q = fromP[c]; q < r; ++q) occ.at<std::uint8_t>(q, c) = 1;
        filled += r - fromP[c];
      }
    }
  }
  const auto lateralAt = [&](int r) {
    const double deg = std::max(p.lateralFillDeg, spacingRad(g.rangeNearEdge(r)) * 180 / M_PI);
    return static_cast<int>(std::floor(deg / g.thetaDeg + 1e-9));
  };
  if (p.lateralFillDeg > 0 || adapt) {
    for (int r = 0; r < occ.rows; ++r) {
      const int lateral = lateralAt(r);
      if (lateral <= 0) continue;
      // Every run of empty pixels with shape on both sides, at most lateral
      // long, is filled. The runs are found with memchr (pixels are 0 / 1),
      // which skips long stretches of ground or shadow a word at a time.
      std::uint8_t* const row = occ.ptr<std::uint8_t>(r);
      std::uint8_t* const end = row + occ.cols;
      auto* shape = static_cast<std::uint8_t*>(std::memchr(row, 1, static_cast<std::size_t>(occ.cols)));
      while (shape) {
        auto* empty = static_cast<std::uint8_t*>(std::memchr(shape, 0, static_cast<std::size_t>(end - shape)));
        if (!empty) break;
        auto* next = static_cast<std::uint8_t*>(std::memchr(empty, 1, static_cast<std::size_t>(end - empty)));
        if (!next) break;  // open to the image's side
        const int gap = static_cast<int>(next - empty);
        if (gap <= lateral) {
          std::memset(empty, 1, static_cast<std::size_t>(gap));
          filled += gap;
        }
        shape = next;
      }
    }
  }
  return filled;
}

int wallOffFieldOfView(cv::Mat& occ, const PolarGeometry& g, const FieldOfView* fov) {
  const int rows = occ.rows, cols = occ.cols;
  if (fov && fov->known()) {
    int set = 0;
    for (int r = 0; r < rows; ++r) {
      float left, right;
      fov->limitsAt(static_cast<float>(g.rangeCentre(r)), left, right);
      // Keep a pixel's margin inside the view: its edge pixels are part-empty.
      const int c0 = std::clamp(g.colOfBearing(left) + 1, 0, cols), c1 = std::clamp(g.colOfBearing(right) - 1, -1, cols - 1);
      std::uint8_t* row = occ.ptr<std::uint8_t>(r);
      for (int c = 0; c < c0; ++c) set += row[c] == 0, row[c] = 1;
      for (int c = std::max(0, c1 + 1); c < cols; ++c) set += row[c] == 0, row[c] = 1;
    }
    return set;
  }
  std::vector<int> first(static_cast<std::size_t>(rows), cols), last(static_cast<std::size_t>(rows), -1);
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* row = occ.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c)
      if (row[c]) {
        first[r] = std::min(first[r], c);
        last[r] = c;
      }
  }
  const int w = std::max(1, static_cast<int>(std::lround(1.0 / g.mu)));
  int set = 0;
  for (int r = 0; r < rows; ++r) {
    int lo = cols, hi = -1;
    for (int q = std::max(0, r - w); q <= std::min(rows - 1, r + w); ++q) {
      lo = std::min(lo, first[q]);
      hi = std::max(hi, last[q]);
    }
    if (hi < 0) continue;
    std::uint8_t* row = occ.ptr<std::uint8_t>(r);
    for (int c = 0; c < lo; ++c) set += row[c] == 0, row[c] = 1;
    for (int c = hi + 1; c < cols; ++c) set += row[c] == 0, row[c] = 1;
  }
  return set;
}

namespace {

// The ground points' counts per pixel of g (saturating at 0xFFFF). Over the
// worker threads, each part counts into its own image and the images are
// added: the same counts whatever the split.
cv::Mat binGround(const PolarPoints& ground, const PolarGeometry& g, float rmax, const CancelToken& cancel) {
  const int rows = g.rows, cols = g.cols;
  const float invMu = static_cast<float>(1.0 / g.mu);
  const float invTheta = static_cast<float>(1.0 / g.thetaDeg);
  const float topF = static_cast<float>(g.bearingMaxDeg);
  const float* ranges = ground.range.data();
  const float* bearings = ground.bearing.data();
  // Pixel indices a block at a time (vectorised), then the counts; a point
  // outside the image gets the index one past it, a sink pixel.
  const std::size_t pixels = static_cast<std::size_t>(rows) * cols;
  const auto count = [&](std::size_t from, std::size_t to, std::uint16_t* counts) {
    constexpr std::size_t kBlock = 4096;
    std::uint32_t at[kBlock];
    for (std::size_t b = from; b < to; b += kBlock) {
      cancel.check();
      const std::size_t n = std::min(kBlock, to - b);
      const float* rb = ranges + b;
      const float* bb = bearings + b;
#pragma omp simd
      for (std::size_t k = 0; k < n; ++k) {
        // Only a counted point's coordinates are converted (a NaN's would be undefined).
        const bool counted = rb[k] < rmax;
        const int row = rows - 1 - static_cast<int>(counted ? rb[k] * invMu : 0.f);
        const int col = static_cast<int>(counted ? (topF - bb[k]) * invTheta : 0.f);
        const bool inside = counted && row >= 0 && row < rows && col >= 0 && col < cols;
        at[k] = inside ? static_cast<std::uint32_t>(row * cols + col) : static_cast<std::uint32_t>(pixels);
      }
      for (std::size_t k = 0; k < n; ++k) {
        std::uint16_t& c = counts[at[k]];
        c = static_cast<std::uint16_t>(c + (c != 0xFFFF));
      }
    }
  };
  // A part's image costs a pass over it to add: worth it from ~200,000 points.
  const int parts = partsFor(ground.size(), 200000);
  std::vector<cv::Mat> images(static_cast<std::size_t>(parts));
  forEachPart(parts, [&](int part) {
    const PartRange r = partRange(ground.size(), part, parts);
    // One row more than the image: the sink pixel (and the rest of its row).
    cv::Mat counts = cv::Mat::zeros(rows + 1, cols, CV_16U);  // continuous
    count(r.begin, r.end, counts.ptr<std::uint16_t>());
    images[static_cast<std::size_t>(part)] = counts.rowRange(0, rows);
  });
  for (int part = 1; part < parts; ++part) cv::add(images[0], images[static_cast<std::size_t>(part)], images[0]);  // saturates
  return images[0];
}

// A coarser level's counts as sums of the finer level's blocks, when each of
// its pixels is a whole block of the finer one's: the defaults' I_1 is 10 x 10
// pixels of I_N (0.5 m / 0.05 m, 1 deg / 0.1 deg; the bearing span is aligned
// to theta_1 and rows are counted from range 0 in both). This is what binning
// the points into I_1 counts -- the same points fall in the same pixel --
// without another pass over them. Empty when the levels do not nest.
cv::Mat countsFromFiner(const cv::Mat& fine, const PolarGeometry& gf, const PolarGeometry& gc) {
  const double kr = gc.mu / gf.mu, kt = gc.thetaDeg / gf.thetaDeg;
  const int ir = static_cast<int>(std::lround(kr)), it = static_cast<int>(std::lround(kt));
  if (ir < 1 || it < 1 || std::fabs(kr - ir) > 1e-6 * kr || std::fabs(kt - it) > 1e-6 * kt ||
      gc.bearingMaxDeg != gf.bearingMaxDeg || (gf.rows + ir - 1) / ir != gc.rows || (gf.cols + it - 1) / it != gc.cols)
    return {};
  std::vector<std::uint32_t> sum(static_cast<std::size_t>(gc.rows) * gc.cols, 0);
  for (int r = 0; r < gf.rows; ++r) {
    // Row r of I_N lies (rows_N - 1 - r) rows above range 0; its block's row
    // lies that many / ir above range 0 in the coarse image.
    const int rc = gc.rows - 1 - (gf.rows - 1 - r) / ir;
    const std::uint16_t* in = fine.ptr<std::uint16_t>(r);
    std::uint32_t* out = sum.data() + static_cast<std::size_t>(rc) * gc.cols;
    for (int cc = 0, c = 0; cc < gc.cols; ++cc) {
      std::uint32_t block = 0;
      for (const int end = std::min(gf.cols, c + it); c < end; ++c) block += in[c];
      out[cc] += block;
    }
  }
  cv::Mat coarse(gc.rows, gc.cols, CV_16U);
  std::uint16_t* out = coarse.ptr<std::uint16_t>();
  for (std::size_t i = 0; i < sum.size(); ++i) out[i] = static_cast<std::uint16_t>(std::min<std::uint32_t>(sum[i], 0xFFFF));
  return coarse;
}

}  // namespace

std::vector<PolarImage> buildPolarImages(const PolarPoints& ground, double sensorHeight,
                                         const PolarParams& p, const CancelToken& cancel,
                                         const FieldOfView* fov, const SamplingDensity* sampling) {
  // The bearing span is that of the ground in view, aligned to theta_1 so that
  // every level's pixel boundaries fall on the coarse ones.
  float bmin = std::numeric_limits<float>::max(), bmax = -bmin;
  const double maxRange = p.sensorReach ? groundReach(ground, p.maxRange, p.muCoarse) : p.maxRange;
  const float rmax = static_cast<float>(maxRange);
  for (std::size_t k = 0; k < ground.size(); ++k) {
    if (!(ground.range[k] < rmax)) continue;
    const float b = ground.bearing[k];
    bmin = b < bmin ? b : bmin;
    bmax = b > bmax ? b : bmax;
  }
  if (bmin > bmax) throw Error("polar images: no ground point within max_range");
  const double top = std::ceil(bmax / p.thetaCoarse + 1e-9) * p.thetaCoarse;
  const double bottom = std::floor(bmin / p.thetaCoarse - 1e-9) * p.thetaCoarse;

  std::vector<PolarImage> images(static_cast<std::size_t>(p.levels));
  for (int i = 0; i < p.levels; ++i) {
    PolarGeometry& g = images[static_cast<std::size_t>(i)].geometry;
    levelResolution(p, i, g.mu, g.thetaDeg);
    g.bearingMaxDeg = top;
    g.rows = static_cast<int>(std::ceil(maxRange / g.mu - 1e-9));
    g.cols = static_cast<int>(std::ceil((top - bottom) / g.thetaDeg - 1e-9));
    if (static_cast<double>(g.rows) * g.cols > 64e6)
      throw Error("polar images: level " + std::to_string(i + 1) + " would have " +
                  std::to_string(g.rows) + " x " + std::to_string(g.cols) +
                  " pixels; use coarser mu/theta or a smaller max_range");
  }
  // The finest level from the points; each coarser one from it where the
  // levels nest (N = 2 with the paper's resolutions), else from the points too.
  const int finest = p.levels - 1;
  PolarImage& fine = images[static_cast<std::size_t>(finest)];
  fine.counts = binGround(ground, fine.geometry, rmax, cancel);
  for (int i = 0; i < finest; ++i) {
    PolarImage& im = images[static_cast<std::size_t>(i)];
    im.counts = countsFromFiner(fine.counts, fine.geometry, im.geometry);
    if (im.counts.empty()) im.counts = binGround(ground, im.geometry, rmax, cancel);
  }
  cancel.check();
  // Hole filling and the view's wall: the levels are independent, one worker
  // thread each.
  const int parts = partsFor(static_cast<std::size_t>(p.levels), 1);
  forEachPart(parts, [&](int part) {
    for (int i = part; i < p.levels; i += parts) {
      PolarImage& im = images[static_cast<std::size_t>(i)];
      cv::Mat mask = im.counts > 0;  // 0/255
      im.occupied = mask / 255;
      im.filledPixels = fillHoles(im.occupied, im.geometry, sensorHeight, p, sampling);
      if (p.fovWall) im.filledPixels += wallOffFieldOfView(im.occupied, im.geometry, fov);
    }
  });
  return images;
}

}  // namespace orchard::trunks
