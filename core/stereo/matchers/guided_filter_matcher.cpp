// GF: cost-volume filtering with the guided filter (Hosni, Rhemann, Bleyer,
// Rother & Gelautz, "Fast cost-volume filtering for visual correspondence and
// beyond", TPAMI 2013), the paper's ref. [26].
//  1. Pixel cost (1 - a) min(|I - I'|, t1) + a min(|dI/dx - dI'/dx|, t2):
//     |I - I'| is the mean absolute difference over B, G, R in [0, 1] and the
//     gradient is the central x-difference of the grey image, as in the
//     authors' code; a = 0.9, t1 = 7/255, t2 = 2/255.
//  2. Each slice is filtered by the colour guided filter (He et al.) with the
//     reference image as guide, r = 9, eps = 1e-4 -- our implementation
//     (guided_filter.h), not cv::ximgproc::guidedFilter, whose colour-guide
//     results differ from the formula (and which cost 5.8 % instead of 4.1 %
//     on Middlebury cones). By default its coefficients are fitted on 2 x 2
//     blocks (He & Sun's fast guided filter): a trunk segment in 0.7 of the
//     time, Middlebury cones 3.19 % bad pixels instead of 3.14 %, ISCC
//     Table III 9.79 % either way (gf_subsample = 1 is exact). Disparities
//     run on OpenCV's threads (the result does not depend on how many).
//  3. WTA.
//  4. Left-right check: the right image's map must agree with the left one
//     within gf_lr_tolerance (Hosni et al.: 0, exactly). Our reading: by
//     default that map is read from the left volume, as SGM's check does
//     (each right pixel takes the disparity whose filtered cost is least
//     along its epipolar line), where Hosni et al. filter a second volume
//     with the right image as guide (gf_right_map = right-guided). The second
//     volume costs 1.3-1.6x the time and scores no better: Middlebury cones
//     3.27 % against 3.14 %, teddy 13.07 against 12.15 % (exact filter);
//     ISCC Table III 9.64 against 9.79 %. A tolerance of 1 px scores cones
//     3.06 %, teddy 12.26 % (ISCC 9.86 %); the default stays the authors'.
//  5. Rejected pixels take the background (smaller) of their nearest valid
//     neighbours on the row, then a weighted median guided by the reference.
// The weighted median is the authors' (bilateral: colour and distance
// weights, sigma_c 0.1, sigma_s 9), computed at the filled pixels only;
// cv::ximgproc::weightedMedianFilter (colour weights only) is an option.
#include <cmath>
#include <limits>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/cost_volume.h"
#include "stereo/matchers/disparity_refinement.h"
#include "stereo/matchers/guided_filter.h"

namespace orchard::stereo::detail {
namespace {

constexpr const char* kRadius = "gf_radius";
constexpr const char* kEps = "gf_eps";
constexpr const char* kSubsample = "gf_subsample";
constexpr const char* kAlpha = "gf_alpha";
constexpr const char* kTauColour = "gf_tau_colour";
constexpr const char* kTauGradient = "gf_tau_gradient";
constexpr const char* kLrCheck = "gf_lr_check";
constexpr const char* kRightMap = "gf_right_map";
constexpr const char* kLrTolerance = "gf_lr_tolerance";
constexpr const char* kFill = "gf_fill";
constexpr const char* kMedianRadius = "gf_median_radius";
constexpr const char* kMedianSigma = "gf_median_sigma";
constexpr const char* kMedianSpace = "gf_median_sigma_space";
constexpr const char* kMedianWeights = "gf_median_weights";

ParamSpecList specs() {
  ParamSpec radius = ParamSpec::integer(kRadius, "r - guided filter radius", 9, 1, 50, "px",
                                        "Radius of the guided filter's square window (side 2r + 1). Hosni et al.: 9.");
  ParamSpec medianRadius = ParamSpec::integer(
      kMedianRadius, "Weighted median radius", 9, 0, 50, "px",
      "Radius of the weighted median that smooths the filled pixels (Hosni et al.: a 19 x 19 window). "
      "0: background fill only.");
  return {
      radius,
      ParamSpec::real(kEps, "eps - guided filter regularisation", 1e-4, 1e-7, 1, 1e-5, "(intensity in [0,1])^2",
                      "Added to the guide's window covariance: smaller keeps finer edges. Hosni et al.: 1e-4."),
      ParamSpec::integer(kSubsample, "s - guided filter subsampling", 2, 1, 4, "px",
                         "He & Sun's fast guided filter: fit the filter's coefficients on s x s blocks "
                         "(radius r / s) and interpolate them back to full resolution, about s^2 less work per "
                         "disparity. 1: the exact filter. 2 costs 0.05 points of bad pixels on Middlebury cones."),
      ParamSpec::real(kAlpha, "alpha - gradient weight", 0.9, 0, 1, 0.05, "fraction",
                      "Weight of the gradient term against the colour term in the pixel cost. Hosni et al.: 0.9."),
      ParamSpec::real(kTauColour, "tau1 - colour truncation", 7, 0.5, 255, 0.5, "grey levels",
                      "Truncation of the colour difference (mean over B, G, R), in 8-bit levels. Hosni et al.: 7 (7/255)."),
      ParamSpec::real(kTauGradient, "tau2 - gradient truncation", 2, 0.5, 255, 0.5, "grey levels",
                      "Truncation of the x-gradient difference, in 8-bit levels. Hosni et al.: 2 (2/255)."),
      ParamSpec::boolean(kLrCheck, "Left-right check", true,
                         "Also compute the other image's map and reject pixels whose match disagrees with it "
                         "(occlusions, mismatches)."),
      ParamSpec::integer(kLrTolerance, "Left-right tolerance", 0, 0, 5, "px",
                         "How far the two maps may disagree and the pixel still pass the check. Hosni et al.: 0 "
                         "(they must agree exactly)."),
      ParamSpec::choice(kRightMap, "Right map for the check", {"volume", "right-guided"}, 0,
                        "volume: the right image's disparities read from the left image's filtered volume "
                        "(each right pixel takes the disparity whose cost along its epipolar line is least, "
                        "as SGM's check does): no second volume. right-guided: Hosni et al.'s, a second "
                        "volume filtered with the right image as guide: about twice the work."),
      ParamSpec::boolean(kFill, "Fill rejected pixels", true,
                         "Fill the pixels the left-right check rejected (background fill + weighted median). "
                         "Off: they stay without disparity."),
      medianRadius,
      ParamSpec::real(kMedianSigma, "sigma_c - weighted median colour", 25.5, 1, 255, 0.5, "grey levels",
                      "Colour scale of the weighted median's weights. Hosni et al.: 0.1 of the intensity "
                      "range (25.5)."),
      ParamSpec::real(kMedianSpace, "sigma_s - weighted median distance", 9, 0.5, 100, 0.5, "px",
                      "Spatial scale of the bilateral weights exp(-|p - q|^2 / sigma_s^2 - |dI|^2 / sigma_c^2). "
                      "Hosni et al.: 9. Bilateral weights only."),
      ParamSpec::choice(kMedianWeights, "Weighted median", {"bilateral", "ximgproc"}, 0,
                        "bilateral: Hosni et al.'s colour + distance weights, computed at the filled pixels only "
                        "(fast); ximgproc: cv::ximgproc::weightedMedianFilter (colour weights exp(-|dI|^2 / "
                        "2 sigma_c^2) over a box, on the filled pixels' neighbourhoods)."),
  };
}

struct GfSettings {
  int radius = 9;
  int subsample = 2;
  double eps = 1e-4;
  float alpha = 0.9f, tauColour = 7 / 255.f, tauGradient = 2 / 255.f;
};

// The guided filter's output at p averages coefficients fitted in windows
// within r of p, each fitted on pixels within r of its centre: 2r in all.
// With subsampling, the grid's windows, interpolation and block edges.
int filterReach(const GfSettings& s) { return ColourGuidedFilter::reach(s.radius, s.subsample); }

// Central x-difference of the grey image (MATLAB's gradient(), as the
// authors use it).
void xGradient(const cv::Mat& bgrUnit, cv::Mat& gx) {
  cv::Mat grey;
  cv::cvtColor(bgrUnit, grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey, gx, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REPLICATE);
}

// Step 1 in one pass: (1 - a) min(mean |dBGR|, t1) + a min(|dGx|, t2).
void pixelCost(const cv::Mat& ref, const cv::Mat& tgt, const cv::Mat& refGx, const cv::Mat& tgtGx,
               const GfSettings& s, cv::Mat& out) {
  const float wColour = (1 - s.alpha) / 3, wGradient = s.alpha;
  const float capColour = 3 * s.tauColour;  // on the sum over B, G, R
  using cv::v_float32x4;
  const v_float32x4 vwc = cv::v_setall_f32(wColour), vwg = cv::v_setall_f32(wGradient);
  const v_float32x4 vcc = cv::v_setall_f32(capColour), vcg = cv::v_setall_f32(s.tauGradient);
  for (int y = 0; y < out.rows; ++y) {
    const float* p = ref.ptr<float>(y);
    const float* q = tgt.ptr<float>(y);
    const float* gp = refGx.ptr<float>(y);
    const float* gq = tgtGx.ptr<float>(y);
    float* o = out.ptr<float>(y);
    int x = 0;
    for (; x + 4 <= out.cols; x += 4) {  // four pixels, B G R deinterleaved
      v_float32x4 pb, pg, pr, qb, qg, qr;
      cv::v_load_deinterleave(p + 3 * x, pb, pg, pr);
      cv::v_load_deinterleave(q + 3 * x, qb, qg, qr);
      const v_float32x4 c = cv::v_absdiff(pb, qb) + cv::v_absdiff(pg, qg) + cv::v_absdiff(pr, qr);
      const v_float32x4 g = cv::v_absdiff(cv::v_load(gp + x), cv::v_load(gq + x));
      cv::v_store(o + x, vwc * cv::v_min(c, vcc) + vwg * cv::v_min(g, vcg));
    }
    for (; x < out.cols; ++x) {
      const float c = std::abs(p[3 * x] - q[3 * x]) + std::abs(p[3 * x + 1] - q[3 * x + 1]) +
                      std::abs(p[3 * x + 2] - q[3 * x + 2]);
      o[x] = wColour * std::min(c, capColour) + wGradient * std::min(std::abs(gp[x] - gq[x]), s.tauGradient);
    }
  }
}

// Steps 1-3 for the pixels of `box` (and the target's winners from the same
// volume, when wanted).
cv::Mat filteredWtaOnBox(const MatchInput& in, const cv::Rect& box, const GfSettings& s, TargetWinners* target) {
  const cv::Size size = in.reference.size();
  CostVolumeJob job;
  job.box = box;
  job.margin = filterReach(s);
  job.range = disparityRange(in);
  const cv::Rect area = jobArea(job, size);
  // One column of context so that the gradient is the full image's.
  const Band colour = makeBand(in.reference, in.target, area, job.range, 1, CV_32FC3, unitFloat);
  const Band gradient = derivedBand(colour, CV_32F, xGradient);
  ColourGuidedFilter filter(colour.referenceAt(area), s.radius, s.eps, box - area.tl(), s.subsample, area.tl());
  job.pixelCost = [&](int d, const cv::Rect& cols, cv::Mat& out) {
    pixelCost(colour.referenceAt(cols), colour.targetAt(cols, d), gradient.referenceAt(cols),
              gradient.targetAt(cols, d), s, out);
  };
  job.aggregate = [&](const cv::Mat& cost, const cv::Rect&, cv::Mat& out) { filter.filter(cost, out); };
  job.parallel = true;  // the closures only read the band and the filter's guide statistics
  return winnerTakesAll(job, size, target);
}

cv::Mat filteredWta(const MatchInput& in, const Region& region, const GfSettings& s, TargetWinners* target = nullptr) {
  return assembleBoxes(region, filterReach(s), in.reference.size(),
                       [&](const cv::Rect& box) { return filteredWtaOnBox(in, box, s, target); });
}

// The pair as the right image's matcher sees it (see matchRight). Fresh
// buffers: flipping into a copied header would overwrite the caller's image.
MatchInput mirrored(const MatchInput& in) {
  MatchInput m;
  m.minDisparity = in.minDisparity;
  m.numDisparities = in.numDisparities;
  cv::flip(in.target, m.reference, 1);
  cv::flip(in.reference, m.target, 1);
  return m;
}

// The right image's map at the pixels the left map points to (x - d, y):
// the only ones the check reads, so the only ones computed. When both images
// are segments (both masks given), only the hits inside the target's
// segment: a pixel of the reference segment whose match falls outside the
// target's segment is rejected outright (its right disparity stays NaN),
// which spares computing GF around stray matches all over the target image.
// A full-image reference (no reference mask) keeps every hit.
cv::Mat rightMapWhereHit(const MatchInput& in, const cv::Mat& left, const GfSettings& s) {
  const int w = left.cols;
  cv::Mat hitMirrored(left.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < left.rows; ++y) {
    const float* l = left.ptr<float>(y);
    uchar* h = hitMirrored.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      if (!std::isfinite(l[x])) continue;
      const int xr = x - static_cast<int>(std::lround(l[x]));
      if (xr >= 0 && xr < w) h[w - 1 - xr] = 255;
    }
  }
  if (!in.referenceMask.empty() && !in.targetMask.empty()) {
    cv::Mat targetMirrored;
    cv::flip(in.targetMask != 0, targetMirrored, 1);
    hitMirrored &= targetMirrored;
  }
  Region hit;
  hit.mask = hitMirrored;
  hit.box = cv::boundingRect(hitMirrored);
  cv::Mat right = filteredWta(mirrored(in), hit, s);
  cv::flip(right, right, 1);
  return right;
}

cv::Mat matchGuidedFilter(const MatchInput& in, const ParamSet& p) {
  GfSettings s;
  s.radius = static_cast<int>(p.integer(kRadius));
  s.eps = p.real(kEps);
  s.subsample = static_cast<int>(p.integer(kSubsample));
  s.alpha = static_cast<float>(p.real(kAlpha));
  s.tauColour = static_cast<float>(p.real(kTauColour) / 255.0);
  s.tauGradient = static_cast<float>(p.real(kTauGradient) / 255.0);
  const Region region = outputRegion(in);
  if (region.box.empty()) return nanImage(in.reference.size());
  if (!p.flag(kLrCheck)) return filteredWta(in, region, s);
  cv::Mat left, right;
  if (p.choice(kRightMap) == "volume") {
    // Candidates: the region's pixels, as the left map has them. When both
    // images are segments, a match outside the target's segment is rejected,
    // as with the right-guided map.
    TargetWinners target(in.reference.size());
    target.candidates = region.mask;
    left = filteredWta(in, region, s, &target);
    right = target.disparity;
    if (!in.referenceMask.empty() && !in.targetMask.empty())
      right.setTo(std::numeric_limits<float>::quiet_NaN(), in.targetMask == 0);
  } else {
    left = filteredWta(in, region, s);
    right = rightMapWhereHit(in, left, s);
  }
  const cv::Mat rejected = leftRightCheck(left, right, static_cast<float>(p.integer(kLrTolerance)) + 0.5f);
  if (p.flag(kFill))
    weightedMedianFill(left, rejected, region.mask, in.reference, region.box,
                       static_cast<int>(p.integer(kMedianRadius)), p.real(kMedianSigma), p.real(kMedianSpace),
                       p.choice(kMedianWeights) == "ximgproc" ? MedianWeights::kXimgproc : MedianWeights::kBilateral);
  return left;
}

}  // namespace

MatcherInfo guidedFilterMatcher() {
  MatcherInfo m;
  m.id = "gf";
  m.label = "GF: guided-filter cost-volume filtering (+ LR check, weighted-median fill)";
  m.source = "Hosni et al., Fast cost-volume filtering for visual correspondence and beyond, TPAMI 2013; "
             "He et al.'s colour guided filter (own, exact), optional cv::ximgproc::weightedMedianFilter";
  m.inPaper = true;
  m.params = specs();
  m.leftReference = matchGuidedFilter;
  return m;
}

}  // namespace orchard::stereo::detail
