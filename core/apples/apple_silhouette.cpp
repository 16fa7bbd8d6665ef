#include "apples/apple_silhouette.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "apples/apple_split.h"
#include "apples/apple_sphere.h"
#include "framework/rng.h"

namespace orchard::apples {

const ParamBindings<SilhouetteParams>& SilhouetteParams::bindings() {
  const SilhouetteParams s;
  static const auto bindings = ParamBindings<SilhouetteParams>()
      .add(&SilhouetteParams::source, ParamSpec::choice("diameter_from", "Diameter from", {"silhouette", "sphere"}, 0,
                        "silhouette: the fruit's outline in the colour image at its depth (the sphere's "
                        "when there is no image or no clear outline); sphere: the RANSAC sphere of stage 5 "
                        "(the paper)."))
      .add(&SilhouetteParams::band, ParamSpec::real("silhouette_band", "Outline inlier band", s.band, 0.5, 10, 0.1, "px",
                      "Outline points this near the circle count for it; the outline beside a leaf or another "
                      "fruit lies off the circle."))
      .add(&SilhouetteParams::iterations, ParamSpec::integer("silhouette_iterations", "Outline RANSAC circles", s.iterations,
                         1, 100000, "", "Circle hypotheses tried per apple, from three outline points each."))
      .add(&SilhouetteParams::background, ParamSpec::real("silhouette_background", "Background allowed inside the outline", s.background,
                      0, 1, 0.01, "", "A circle counts only when at most this share of its area shows depth beyond the "
                      "back of the largest fruit: a circle spanning two touching fruit, or grown over the "
                      "background, holds such pixels."))
      .add(&SilhouetteParams::agreement, ParamSpec::real("sphere_agreement", "Sphere kept at outline agreement", s.agreement,
                      0, 2, 0.05, "", "The sphere's diameter is kept when its projected outline holds at least this "
                      "share of the outline points the best circle holds (0: always the sphere; above 1: always "
                      "the silhouette)."))
      .use(&SilhouetteParams::fruitMin, SplitParams::bindings(), &SplitParams::fruitMin)
      .use(&SilhouetteParams::fruitMax, SplitParams::bindings(), &SplitParams::fruitMax)
      .use(&SilhouetteParams::seed, SphereFitParams::bindings(), &SphereFitParams::seed);
  return bindings;
}

ColourSource::ColourSource(const RgbdFrame* rgbd, const PointCloud& cloud) {
  if (rgbd && !rgbd->color.empty() && rgbd->color.type() == CV_8UC3) {
    rgbd_ = rgbd;
    width_ = rgbd->color.cols;
    height_ = rgbd->color.rows;
    if (rgbd->depth.type() == CV_16UC1 && rgbd->depth.size() == rgbd->color.size()) {
      depth_ = &rgbd->depth;
      unit_ = static_cast<float>(rgbd->intrinsics.depthUnitM);  // as rgbdToCloud scales it
    }
  } else if (cloud.isOrganized() && cloud.hasColor() && cloud.rgb.size() == cloud.size()) {
    cloud_ = &cloud;
    width_ = static_cast<int>(cloud.width);
    height_ = static_cast<int>(cloud.height);
  }
}

double radiusFromSilhouette(double radiusPx, double frontDepth, double focal) {
  // r_px = f R / sqrt(z_c^2 - R^2), z_c = z_f + R: a fixed point in R that
  // converges in a few steps (R << z_f).
  double R = radiusPx * frontDepth / focal;
  for (int i = 0; i < 20; ++i) {
    const double zc = frontDepth + R;
    const double next = radiusPx * std::sqrt(std::max(0.0, zc * zc - R * R)) / focal;
    if (std::fabs(next - R) < 1e-9) return next;
    R = next;
  }
  return R;
}

namespace {

struct Circle {
  double u = 0, v = 0, r = 0;
};

bool circleThrough(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c, Circle& out) {
  const double d = 2 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  if (std::fabs(d) < 1e-9) return false;  // collinear
  const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
  out.u = (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d;
  out.v = (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d;
  out.r = std::hypot(a.x - out.u, a.y - out.v);
  return std::isfinite(out.r);
}

// The columns x0..x1 (within lo..hi) of row y inside the disc
// (x - mu)^2 + (y - mv)^2 <= reach2; false when the row misses it. The span
// from the square root is corrected at its ends, so it holds exactly the
// pixels the inequality admits.
bool discSpan(double mu, double mv, double reach2, int y, int lo, int hi, int& x0, int& x1) {
  const double dy2 = (y - mv) * (y - mv);
  if (dy2 > reach2) return false;
  const double half = std::sqrt(reach2 - dy2);
  auto inside = [&](int x) { return (x - mu) * (x - mu) + dy2 <= reach2; };
  x0 = static_cast<int>(std::ceil(mu - half));
  x1 = static_cast<int>(std::floor(mu + half));
  while (inside(x0 - 1)) --x0;
  while (!inside(x0) && x0 <= x1) ++x0;
  while (inside(x1 + 1)) ++x1;
  while (!inside(x1) && x1 >= x0) --x1;
  x0 = std::max(x0, lo), x1 = std::min(x1, hi);
  return x0 <= x1;
}

// One row of the search disc, columns x0..x1: keep[] = 255 where the colour
// passes, back[] = 1 where the depth lies beyond `far` (such a pixel is not
// coloured). The row pointers come from the caller (bgr or rgb, raw or
// depth, one of each or none); __restrict: the byte stores alias nothing the
// loop reads, so nothing is reloaded after each.
void classifyRow(const ColourRule& rule, const std::uint8_t* bgr, const std::uint32_t* rgb, const std::uint16_t* raw,
                 float unit, const Eigen::Vector3f* depth, double far, int x0, int x1, std::uint8_t* __restrict keep,
                 std::uint8_t* __restrict back) {
  const float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (int gx = x0, i = 0; gx <= x1; ++gx, ++i) {
    // 0 counts: no point (NaN in the cloud), never behind.
    const float z = raw ? (raw[gx] ? static_cast<float>(raw[gx]) * unit : kNaN) : depth ? depth[gx].z() : kNaN;
    if (z > far) {
      back[i] = 1;
      continue;
    }
    std::uint8_t r, g, b;
    if (bgr) {
      b = bgr[3 * gx], g = bgr[3 * gx + 1], r = bgr[3 * gx + 2];
    } else {
      const std::uint32_t c = rgb[gx];
      r = static_cast<std::uint8_t>(c >> 16), g = static_cast<std::uint8_t>(c >> 8), b = static_cast<std::uint8_t>(c);
    }
    keep[i] = rule.keep(r, g, b) ? 255 : 0;
  }
}

// Of the 8-connected regions of `mask`, the label of the one holding most
// seeds (ties: the lower label); 0 when no seed is on the mask. (A flood fill
// from the seeds alone was slower: OpenCV's labelling runs at about a
// nanosecond a pixel, and the fruit covers a third of the disc.)
int largestVotedRegion(const cv::Mat& mask, const std::vector<cv::Point>& seeds, cv::Mat& labels) {
  const int regions = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<int> votes(static_cast<std::size_t>(regions), 0);
  const cv::Rect all(0, 0, mask.cols, mask.rows);
  for (const cv::Point& q : seeds)
    if (all.contains(q)) ++votes[static_cast<std::size_t>(labels.at<int>(q))];
  votes[0] = 0;  // background
  const auto best = std::max_element(votes.begin(), votes.end());
  return *best > 0 ? static_cast<int>(best - votes.begin()) : 0;
}

// Outline points as two arrays: the inlier count, 200 times per apple over
// every point, then runs two points per SSE2 instruction.
struct Outline {
  std::vector<double> x, y;
  std::size_t size() const { return x.size(); }
  cv::Point2d operator[](std::size_t i) const { return {x[i], y[i]}; }
};

// |(|p - c| - r)| < band, compared in squares (no square root per point).
int countOn(const Outline& pts, const Circle& c, double band) {
  const double lo = std::max(0.0, c.r - band), lo2 = lo * lo, hi2 = (c.r + band) * (c.r + band);
  const double* xs = pts.x.data();
  const double* ys = pts.y.data();
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double dx = xs[i] - c.u, dy = ys[i] - c.v, d2 = dx * dx + dy * dy;
    n += (d2 > lo2) & (d2 < hi2);
  }
  return n;
}

// Gauss-Newton on the geometric residuals |p - c| - r of the inliers.
Circle refine(const Outline& pts, Circle c, double band) {
  std::vector<cv::Point2d> in;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (std::fabs(std::hypot(pts.x[i] - c.u, pts.y[i] - c.v) - c.r) < band) in.push_back(pts[i]);
  if (in.size() < 3) return c;
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (const auto& p : in) {
      const double dx = p.x - c.u, dy = p.y - c.v, len = std::hypot(dx, dy);
      if (len < 1e-12) continue;
      const Eigen::Vector3d J(-dx / len, -dy / len, -1.0);
      JtJ += J * J.transpose();
      Jte += J * (len - c.r);
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jte);
    if (!step.allFinite()) break;
    c.u += step(0), c.v += step(1), c.r += step(2);
    if (step.norm() < 1e-6) break;
  }
  return c;
}

}  // namespace

void measureSilhouette(Apple& a, const PointCloud& cloud, const ColourSource& colour, const ColourRule& rule,
                       const CameraIntrinsics& k, const SilhouetteParams& p, std::uint64_t stream) {
  a.silhouette = {};
  if (a.indices.empty() || !colour.available()) return;
  // The apple's pixels and the depth of its front.
  std::vector<cv::Point> pixels;
  std::vector<float> z;
  pixels.reserve(a.indices.size());
  z.reserve(a.indices.size());
  double mu = 0, mv = 0;
  // An organized cloud on the image's grid gives the pixel by its index.
  const bool grid = cloud.isOrganized() && static_cast<int>(cloud.width) == colour.width() &&
                    static_cast<int>(cloud.height) == colour.height();
  for (std::uint32_t i : a.indices) {
    const Eigen::Vector3f& q = cloud.points[i];
    if (!(q.z() > 0)) continue;
    int u, v;
    if (grid) {
      u = static_cast<int>(i % cloud.width), v = static_cast<int>(i / cloud.width);
    } else {
      const Eigen::Vector2d uv = k.project(q.cast<double>());
      u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    }
    if (u < 0 || v < 0 || u >= colour.width() || v >= colour.height()) continue;
    pixels.emplace_back(u, v);
    z.push_back(q.z());
    mu += u, mv += v;
  }
  if (pixels.empty()) return;
  mu /= static_cast<double>(pixels.size());
  mv /= static_cast<double>(pixels.size());
  const auto nth = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 20);
  std::nth_element(z.begin(), nth, z.end());
  const double zf = *nth;
  const double focal = 0.5 * (k.fx + k.fy), scale = focal / zf;
  // Never wider than the image (a point near the camera would make it huge).
  const double reach = std::min(1.3 * 0.5 * p.fruitMax * scale, std::hypot(colour.width(), colour.height()));

  // 1. The colour rule on the disc around the apple's pixels, less what lies
  //    behind the fruit (brown soil or bark passes a red rule too). Row by
  //    row over the disc's span: the pass touches each disc pixel once.
  const cv::Rect disc = cv::Rect(static_cast<int>(std::floor(mu - reach)), static_cast<int>(std::floor(mv - reach)),
                                 static_cast<int>(std::ceil(2 * reach)) + 1, static_cast<int>(std::ceil(2 * reach)) + 1) &
                        cv::Rect(0, 0, colour.width(), colour.height());
  if (disc.area() == 0) return;
  cv::Mat mask = cv::Mat::zeros(disc.size(), CV_8U);
  cv::Mat behind = cv::Mat::zeros(disc.size(), CV_8U);  // depth beyond the fruit, for step 4
  const double far = zf + p.fruitMax;                   // beyond the back of the largest fruit
  const double reach2 = reach * reach;
  const float unit = colour.depthUnit();
  for (int y = 0; y < disc.height; ++y) {
    const int gy = y + disc.y;
    int x0, x1;
    if (!discSpan(mu, mv, reach2, gy, disc.x, disc.x + disc.width - 1, x0, x1)) continue;
    // Depth only where the cloud lies on the image's grid (no depth, no
    // "behind" otherwise); the frame's raw rows give the cloud's z.
    const std::uint16_t* raw = grid ? colour.depthRow(gy) : nullptr;
    const Eigen::Vector3f* depth = grid && !raw ? cloud.points.data() + static_cast<std::size_t>(gy) * cloud.width : nullptr;
    classifyRow(rule, colour.bgrRow(gy), colour.rgbRow(gy), raw, unit, depth, far, x0, x1,
                mask.ptr<std::uint8_t>(y) + (x0 - disc.x), behind.ptr<std::uint8_t>(y) + (x0 - disc.x));
  }
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));

  // 2. The region holding most of the apple's pixels, 5x5 closing on its
  //    box. 4 px around the box keep the closing exact: the dilation reaches
  //    2 px beyond the region and the erosion reads 2 px further.
  std::vector<cv::Point> local;
  local.reserve(pixels.size());
  for (const cv::Point& q : pixels) local.push_back(q - disc.tl());
  cv::Mat labels;
  const int region = largestVotedRegion(mask, local, labels);
  if (region == 0) return;
  cv::Mat whole = labels == region;
  const cv::Rect tight = cv::boundingRect(whole);
  const cv::Rect box = cv::Rect(tight.x - 4, tight.y - 4, tight.width + 8, tight.height + 8) & cv::Rect(0, 0, disc.width, disc.height);
  cv::Mat fruit;
  cv::morphologyEx(whole(box), fruit, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}), {-1, -1}, 1,
                   cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);

  // 3. Its outline, less what the search disc or the image border cut.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fruit, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, disc.tl() + box.tl());
  Outline outline;
  for (const auto& c : contours)
    for (const cv::Point& g : c) {
      if (std::hypot(g.x - mu, g.y - mv) >= reach - 2) continue;
      if (g.x <= 0 || g.y <= 0 || g.x >= colour.width() - 1 || g.y >= colour.height() - 1) continue;
      outline.x.push_back(g.x);
      outline.y.push_back(g.y);
    }
  a.silhouette.frontDepth = zf;
  a.silhouette.outline = static_cast<int>(outline.size());
  if (outline.size() < 12) return;

  // 4. A RANSAC circle on the outline. What the camera sees behind the fruit
  //    cannot lie inside its outline: a circle spanning two touching fruit,
  //    or grown over the background, holds pixels whose depth is beyond the
  //    back of the largest fruit. Leaves in front are no evidence either way;
  //    the rim (2 px) is left out, as the sensor mixes fruit and background
  //    there. Sampled every 2 px: the test weighs areas, not single pixels.
  const double rMin = 0.5 * p.fruitMin * scale, rMax = 0.5 * p.fruitMax * scale;
  auto seesThrough = [&](const Circle& c) {
    const double r = c.r - 2;
    if (r <= 0) return false;
    const int x0 = std::max(0, static_cast<int>(std::ceil(c.u - r)) - disc.x), x1 = std::min(disc.width - 1, static_cast<int>(c.u + r) - disc.x);
    const int y0 = std::max(0, static_cast<int>(std::ceil(c.v - r)) - disc.y), y1 = std::min(disc.height - 1, static_cast<int>(c.v + r) - disc.y);
    int n = 0;
    for (int y = y0; y <= y1; y += 2) {
      const std::uint8_t* row = behind.ptr<std::uint8_t>(y);
      const double dy = y + disc.y - c.v;
      for (int x = x0; x <= x1; x += 2) {
        const double dx = x + disc.x - c.u;
        n += row[x] && dx * dx + dy * dy < r * r;
      }
    }
    return 4.0 * n > p.background * M_PI * c.r * c.r;
  };
  Rng rng = Rng::stream(p.seed, stream);
  const auto n = static_cast<std::uint32_t>(outline.size());
  Circle best;
  int bestCount = -1;
  for (int it = 0; it < p.iterations; ++it) {
    Circle c;
    if (!circleThrough(outline[rng.below(n)], outline[rng.below(n)], outline[rng.below(n)], c)) continue;
    if (c.r < rMin || c.r > rMax) continue;
    const int count = countOn(outline, c, p.band);
    if (count > bestCount && !seesThrough(c)) bestCount = count, best = c;
  }
  if (bestCount < 0) return;
  const Circle refined = refine(outline, best, p.band);
  if (std::isfinite(refined.r) && refined.r >= rMin && refined.r <= rMax && !seesThrough(refined)) best = refined;
  const int on = countOn(outline, best, p.band);
  if (4 * on < static_cast<int>(outline.size())) return;
  a.silhouette.u = best.u;
  a.silhouette.v = best.v;
  a.silhouette.radius = best.r;
  a.silhouette.inliers = on;
  a.silhouette.valid = true;
  // 5. The sphere's own silhouette on the same outline: where it holds at
  //    least `sphere_agreement` of the best circle's inliers, the sphere is
  //    consistent with the image and its diameter (from 3D, finer than the
  //    pixel grid) is kept.
  const double R = 0.5 * a.sphereDiameter;
  if (a.centre.z() > R && R > 0) {
    const Eigen::Vector2d uv = k.project(a.centre);
    const Circle sphere{uv.x(), uv.y(), focal * R / std::sqrt(a.centre.z() * a.centre.z() - R * R)};
    a.silhouette.sphereInliers = countOn(outline, sphere, p.band);
  }
  a.silhouette.sphereKept = a.silhouette.sphereInliers >= p.agreement * on;
  if (!a.silhouette.sphereKept) a.diameter = 2 * radiusFromSilhouette(best.r, zf, focal);
}

void measureDiameters(std::vector<Apple>& apples, const PointCloud& cloud, const RgbdFrame* rgbd,
                      const CameraIntrinsics* k, const ColorFilterParams& rule, const SilhouetteParams& p,
                      const CancelToken& cancel) {
  // Stage 7 may re-run alone on stage 6's apples: start from the sphere.
  for (Apple& a : apples) {
    a.diameter = a.sphereDiameter;
    a.silhouette = {};
  }
  if (p.source == DiameterSource::Sphere || !k) return;
  const ColourSource colour(rgbd, cloud);
  if (!colour.available()) return;
  const ColourRule table(rule);
  for (std::size_t i = 0; i < apples.size(); ++i) {
    cancel.check();
    measureSilhouette(apples[i], cloud, colour, table, *k, p, 2000003 + i);
  }
}

}  // namespace orchard::apples
