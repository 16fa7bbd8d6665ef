// OpenCV's own matchers (calib3d), not in the paper's Table III:
//  * bm: cv::StereoBM (Konolige's block matching: x-Sobel prefilter, SAD on
//    grey, texture and uniqueness checks, optional speckle filter). A close
//    relative of FW, not the same thing.
//  * sgbm / sgbm-3way: cv::StereoSGBM in MODE_SGBM (5 paths) and
//    MODE_SGBM_3WAY (OpenCV's faster 3-way variant), Birchfield-Tomasi cost on
//    the colour image, P1 = 8 * 3 * b^2, P2 = 32 * 3 * b^2 as in OpenCV's
//    stereo_match sample and the spec's validation.
// SGBM can be followed by the WLS post-filter of ximgproc (Min et al. 2014,
// with the right-view matcher from createRightMatcher): a boolean per SGBM
// mode rather than separate ids, since it is a step after the same matcher.
// All run on padded crops (padded_matching.h, pitfall 11).
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

#include "stereo/matchers/padded_matching.h"

namespace orchard::stereo::detail {
namespace {

ParamSpec oddBlock(const std::string& key, long long def, long long min, const std::string& help) {
  ParamSpec s = ParamSpec::integer(key, "Block size", def, min, 51, "px", help);
  s.step = 2;
  return s;
}

// ---- bm ------------------------------------------------------------------

constexpr const char* kBmBlock = "bm_block";
constexpr const char* kBmPrefilterCap = "bm_prefilter_cap";
constexpr const char* kBmTexture = "bm_texture_threshold";
constexpr const char* kBmUniqueness = "bm_uniqueness";
constexpr const char* kBmSpeckleWindow = "bm_speckle_window";
constexpr const char* kBmSpeckleRange = "bm_speckle_range";

cv::Mat matchBm(const MatchInput& in, const ParamSet& p) {
  const int block = oddWindow(p, kBmBlock);
  const int nd = roundUpTo16(in.numDisparities);
  PaddedGeometry g;
  g.margin = block / 2 + 1;
  g.band = in.minDisparity + nd + block / 2;
  g.minSize = block + 2;
  return matchPadded(in, g, [&](const cv::Mat& ref, const cv::Mat& tgt) {
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(nd, block);
    bm->setMinDisparity(in.minDisparity);
    bm->setPreFilterCap(static_cast<int>(p.integer(kBmPrefilterCap)));
    bm->setTextureThreshold(static_cast<int>(p.integer(kBmTexture)));
    bm->setUniquenessRatio(static_cast<int>(p.integer(kBmUniqueness)));
    bm->setSpeckleWindowSize(static_cast<int>(p.integer(kBmSpeckleWindow)));
    bm->setSpeckleRange(static_cast<int>(p.integer(kBmSpeckleRange)));
    cv::Mat l, r, d;
    cv::cvtColor(ref, l, cv::COLOR_BGR2GRAY);  // StereoBM is grey only
    cv::cvtColor(tgt, r, cv::COLOR_BGR2GRAY);
    bm->compute(l, r, d);
    return fromFixedPoint(d, in.minDisparity, in.minDisparity + in.numDisparities);
  });
}

ParamSpecList bmSpecs() {
  return {
      oddBlock(kBmBlock, 9, 5, "Side of the SAD block (odd, >= 5). 9 as in the spec's validation (OpenCV's default is 21)."),
      ParamSpec::integer(kBmPrefilterCap, "Prefilter cap", 31, 1, 63, "grey levels",
                         "Clip of the x-Sobel prefiltered image (OpenCV default 31)."),
      ParamSpec::integer(kBmTexture, "Texture threshold", 10, 0, 10000, "prefiltered levels",
                         "Blocks whose summed prefiltered texture is below this get no disparity (OpenCV default 10)."),
      ParamSpec::integer(kBmUniqueness, "Uniqueness ratio", 15, 0, 100, "%",
                         "The best cost must beat every other (beyond +-1) by this margin, else no disparity "
                         "(OpenCV default 15)."),
      ParamSpec::integer(kBmSpeckleWindow, "Speckle window", 0, 0, 1000, "px",
                         "Connected regions of at most this many pixels are invalidated as speckles; 0: off."),
      ParamSpec::integer(kBmSpeckleRange, "Speckle range", 2, 0, 64, "px",
                         "Largest disparity step within one speckle region (used when the window is > 0)."),
  };
}

// ---- sgbm, sgbm-3way -----------------------------------------------------

struct SgbmKeys {
  std::string block, p1, p2, uniqueness, disp12, prefilterCap, speckleWindow, speckleRange, wls, lambda, sigma;
  explicit SgbmKeys(const std::string& prefix)
      : block(prefix + "block"), p1(prefix + "p1"), p2(prefix + "p2"), uniqueness(prefix + "uniqueness"),
        disp12(prefix + "disp12_max_diff"), prefilterCap(prefix + "prefilter_cap"),
        speckleWindow(prefix + "speckle_window"), speckleRange(prefix + "speckle_range"), wls(prefix + "wls"),
        lambda(prefix + "wls_lambda"), sigma(prefix + "wls_sigma") {}
};

ParamSpecList sgbmSpecs(const SgbmKeys& k) {
  return {
      oddBlock(k.block, 5, 1, "Side of the matched block (odd). 5 as in the spec's validation."),
      ParamSpec::real(k.p1, "P1 factor", 8, 0, 1000, 1, "x channels x block^2",
                      "Penalty for a disparity change of 1 between neighbours, as a multiple of "
                      "3 * block^2 (OpenCV sample: 8)."),
      ParamSpec::real(k.p2, "P2 factor", 32, 0, 10000, 1, "x channels x block^2",
                      "Penalty for larger disparity changes, as a multiple of 3 * block^2 (OpenCV sample: 32). "
                      "Kept above P1."),
      ParamSpec::integer(k.uniqueness, "Uniqueness ratio", 0, 0, 100, "%",
                         "Margin by which the best cost must beat the second best; 0: off (OpenCV default)."),
      ParamSpec::integer(k.disp12, "Left-right tolerance", 1, 1, 1000, "px",
                         "Largest disagreement with the right-to-left match. OpenCV applies this check at 1 px "
                         "even when asked for less; a large value turns it off."),
      ParamSpec::integer(k.prefilterCap, "Prefilter cap", 0, 0, 1000, "grey levels",
                         "Clip of the x-derivative prefilter; OpenCV uses at least 15 (0 = OpenCV default)."),
      ParamSpec::integer(k.speckleWindow, "Speckle window", 0, 0, 1000, "px",
                         "Connected regions of at most this many pixels are invalidated as speckles; 0: off."),
      ParamSpec::integer(k.speckleRange, "Speckle range", 2, 0, 64, "px",
                         "Largest disparity step within one speckle region (used when the window is > 0)."),
      ParamSpec::boolean(k.wls, "WLS post-filter", false,
                         "Smooth and fill the disparity with ximgproc's weighted-least-squares filter, guided by "
                         "the reference image and using the right view's match for confidence."),
      ParamSpec::real(k.lambda, "WLS lambda", 8000, 0, 100000, 500, "smoothness weight",
                      "Strength of the WLS smoothing (ximgproc's usual 8000)."),
      ParamSpec::real(k.sigma, "WLS colour sigma", 1.5, 0.1, 10, 0.1, "edge scale",
                      "Edge sensitivity of the WLS filter to the guide image (ximgproc's usual 1.5)."),
  };
}

cv::Mat matchSgbm(const MatchInput& in, const ParamSet& p, const SgbmKeys& k, int mode) {
  const int block = oddWindow(p, k.block);
  const int nd = roundUpTo16(in.numDisparities);
  const int area = 3 * block * block;  // channels x block^2: colour images
  const int p1 = static_cast<int>(p.real(k.p1) * area);
  const int p2 = std::max(p1 + 1, static_cast<int>(p.real(k.p2) * area));
  const bool wls = p.flag(k.wls);
  PaddedGeometry g;
  g.margin = block / 2 + 1;
  g.band = in.minDisparity + nd + block / 2;
  g.minSize = block + 2;
  return matchPadded(in, g, [&](const cv::Mat& ref, const cv::Mat& tgt) {
    cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
        in.minDisparity, nd, block, p1, p2, static_cast<int>(p.integer(k.disp12)),
        static_cast<int>(p.integer(k.prefilterCap)), static_cast<int>(p.integer(k.uniqueness)),
        static_cast<int>(p.integer(k.speckleWindow)), static_cast<int>(p.integer(k.speckleRange)), mode);
    cv::Mat d;
    sgbm->compute(ref, tgt, d);
    if (wls) {
      cv::Ptr<cv::StereoMatcher> right = cv::ximgproc::createRightMatcher(sgbm);
      cv::Mat dr, filtered;
      right->compute(tgt, ref, dr);
      cv::Ptr<cv::ximgproc::DisparityWLSFilter> filter = cv::ximgproc::createDisparityWLSFilter(sgbm);
      filter->setLambda(p.real(k.lambda));
      filter->setSigmaColor(p.real(k.sigma));
      filter->filter(d, ref, filtered, dr, cv::Rect(), tgt);
      d = filtered;
    }
    return fromFixedPoint(d, in.minDisparity, in.minDisparity + in.numDisparities);
  });
}

MatcherInfo sgbmInfo(const std::string& id, const std::string& label, int mode) {
  MatcherInfo m;
  m.id = id;
  m.label = label;
  m.source = "Hirschmuller, Stereo processing by semiglobal matching and mutual information, TPAMI 2008; "
             "cv::StereoSGBM (+ cv::ximgproc::createDisparityWLSFilter)";
  const SgbmKeys keys(keyPrefix(id));
  m.params = sgbmSpecs(keys);
  m.leftReference = [keys, mode](const MatchInput& in, const ParamSet& p) { return matchSgbm(in, p, keys, mode); };
  return m;
}

}  // namespace

MatcherInfo blockMatcher() {
  MatcherInfo m;
  m.id = "bm";
  m.label = "BM: OpenCV block matching (grey SAD, prefilter, texture/uniqueness checks)";
  m.source = "Konolige, Small vision systems, 1997; cv::StereoBM";
  m.params = bmSpecs();
  m.leftReference = matchBm;
  return m;
}

MatcherInfo sgbmMatcher() {
  return sgbmInfo("sgbm", "SGBM: OpenCV semi-global block matching, 5 paths (optional WLS)",
                  cv::StereoSGBM::MODE_SGBM);
}

MatcherInfo sgbm3WayMatcher() {
  return sgbmInfo("sgbm-3way", "SGBM 3-way: OpenCV semi-global block matching, 3-way variant (optional WLS)",
                  cv::StereoSGBM::MODE_SGBM_3WAY);
}

}  // namespace orchard::stereo::detail
