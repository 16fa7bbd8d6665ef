// Census-family matchers of opencv_contrib's stereo module (opencv2/stereo.hpp):
//  * census-bm: cv::stereo::StereoBinaryBM -- a binary descriptor per pixel
//    (modified census by default), Hamming cost summed over a window, WTA
//    with a confidence check, 1x9 + 9x1 medians, small-region removal.
//  * census-sgbm: cv::stereo::StereoBinarySGBM -- the same descriptors under
//    semi-global matching.
// Quirks of the 4.6 module handled here: StereoBinaryBM writes into an output
// the caller must allocate (8-bit, disparity x scale factor; an unallocated
// output crashes), fixes its disparity count when created, and ignores
// minDisparity -- so a minimum disparity is obtained by shifting the target
// right instead. Its output 0 means "no disparity", and so does 1: the
// small-region removal marks the holes it leaves with 1. And it rejects
// exact matches: Matching::minim() gives up when the best Hamming cost is 0,
// so noise-free synthetic shifts (and flat black backgrounds) get nothing;
// real images have enough noise. Both run on padded crops (padded_matching.h).
#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/stereo.hpp>

#include "stereo/matchers/padded_matching.h"

namespace orchard::stereo::detail {
namespace {

const std::vector<std::string> kKernelNames = {"census", "sparse_census", "cs_census", "modified_cs_census",
                                               "modified_census", "mean_variation", "star"};
// In the order of cv::stereo's CV_DENSE_CENSUS ... CV_STAR_KERNEL enum.
const int kKernels[] = {cv::stereo::CV_DENSE_CENSUS,          cv::stereo::CV_SPARSE_CENSUS,
                        cv::stereo::CV_CS_CENSUS,             cv::stereo::CV_MODIFIED_CS_CENSUS,
                        cv::stereo::CV_MODIFIED_CENSUS_TRANSFORM, cv::stereo::CV_MEAN_VARIATION,
                        cv::stereo::CV_STAR_KERNEL};

ParamSpec kernelSpec(const std::string& key, int def) {
  return ParamSpec::choice(key, "Descriptor", kKernelNames, def,
                           "Binary descriptor compared by Hamming distance: census (centre vs every window "
                           "pixel), sparse census (every other pixel), centre-symmetric census, modified CS, "
                           "modified census (mean instead of centre), mean variation, or star kernel.");
}

ParamSpec oddSpec(const std::string& key, const std::string& label, long long def, long long min, long long max,
                  const std::string& help) {
  ParamSpec s = ParamSpec::integer(key, label, def, min, max, "px", help);
  s.step = 2;
  return s;
}

// Target shifted right by `shift` columns (black on the left): disparity d
// of the pair becomes d - shift, for matchers without a minimum disparity.
cv::Mat shiftedRight(const cv::Mat& image, int shift) {
  if (shift <= 0) return image;
  cv::Mat out(image.size(), image.type(), cv::Scalar::all(0));
  if (shift < image.cols) image.colRange(0, image.cols - shift).copyTo(out.colRange(shift, image.cols));
  return out;
}

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// ---- census-bm -----------------------------------------------------------

constexpr const char* kBmBlock = "census_bm_block";
constexpr const char* kBmWindow = "census_bm_window";
constexpr const char* kBmKernel = "census_bm_kernel";
constexpr const char* kBmSpeckle = "census_bm_speckle_window";

cv::Mat matchCensusBm(const MatchInput& in, const ParamSet& p) {
  const int block = oddWindow(p, kBmBlock), window = oddWindow(p, kBmWindow);
  const int nd = roundUpTo16(in.numDisparities);
  // Disparity x scale must fit the 8-bit output; 4 gives quarter pixels.
  const int scale = std::clamp(255 / nd, 1, 4);
  PaddedGeometry g;
  g.margin = std::max(block, window) / 2 + 5;  // + the 9-tap medians' reach
  g.band = nd + std::max(block, window) / 2;
  g.band += in.minDisparity;
  g.minSize = std::max(block, window) + 10;
  const int kernel = kKernels[static_cast<int>(p.value(kBmKernel))];
  return matchPadded(in, g, [&](const cv::Mat& ref, const cv::Mat& tgt) {
    cv::Ptr<cv::stereo::StereoBinaryBM> bm = cv::stereo::StereoBinaryBM::create(nd, block);
    bm->setBinaryKernelType(kernel);
    bm->setAgregationWindowSize(window);
    bm->setSpeckleWindowSize(static_cast<int>(p.integer(kBmSpeckle)));
    bm->setScalleFactor(scale);
    cv::Mat d8(ref.size(), CV_8U, cv::Scalar(0));  // must be allocated by the caller
    bm->compute(grey(ref), grey(shiftedRight(tgt, in.minDisparity)), d8);
    cv::Mat d;
    d8.convertTo(d, CV_32F, 1.0 / scale, in.minDisparity);
    d.setTo(std::numeric_limits<float>::quiet_NaN(), d8 <= 1);  // 0: rejected; 1: hole left by region removal
    d.setTo(std::numeric_limits<float>::quiet_NaN(), d >= in.minDisparity + in.numDisparities);
    return d;
  });
}

ParamSpecList censusBmSpecs() {
  return {
      oddSpec(kBmBlock, "Descriptor window", 9, 5, 31, "Side of the window the binary descriptor is computed on (odd, >= 5)."),
      oddSpec(kBmWindow, "Aggregation window", 9, 3, 51, "Side of the window Hamming costs are summed over (odd)."),
      kernelSpec(kBmKernel, 4),
      ParamSpec::integer(kBmSpeckle, "Small-region size", 0, 0, 1000, "px",
                         "Regions of at most this many pixels are replaced by their surroundings' mean "
                         "(the module's small-region removal); 0: off."),
  };
}

// ---- census-sgbm ---------------------------------------------------------

constexpr const char* kSgBlock = "census_sgbm_block";
constexpr const char* kSgKernel = "census_sgbm_kernel";
const std::string kSgP1 = "census_sgbm_p1";
const std::string kSgP2 = "census_sgbm_p2";
constexpr const char* kSgUniqueness = "census_sgbm_uniqueness";
const std::string kSgDisp12 = "census_sgbm_disp12_max_diff";
constexpr const char* kSgSpeckleWindow = "census_sgbm_speckle_window";
constexpr const char* kSgSpeckleRange = "census_sgbm_speckle_range";

cv::Mat matchCensusSgbm(const MatchInput& in, const ParamSet& p) {
  const int block = oddWindow(p, kSgBlock);
  const int nd = roundUpTo16(in.numDisparities);
  const int p1 = static_cast<int>(p.integer(kSgP1));
  const int p2 = std::max(p1 + 1, static_cast<int>(p.integer(kSgP2)));
  PaddedGeometry g;
  g.margin = block / 2 + 1;
  g.band = in.minDisparity + nd + block / 2;
  g.minSize = block + 2;
  const int kernel = kKernels[static_cast<int>(p.value(kSgKernel))];
  return matchPadded(in, g, [&](const cv::Mat& ref, const cv::Mat& tgt) {
    cv::Ptr<cv::stereo::StereoBinarySGBM> sgbm = cv::stereo::StereoBinarySGBM::create(
        0, nd, block, p1, p2, static_cast<int>(p.integer(kSgDisp12)), 0,
        static_cast<int>(p.integer(kSgUniqueness)), static_cast<int>(p.integer(kSgSpeckleWindow)),
        static_cast<int>(p.integer(kSgSpeckleRange)), cv::stereo::StereoBinarySGBM::MODE_SGBM);
    sgbm->setBinaryKernelType(kernel);
    sgbm->setSubPixelInterpolationMethod(cv::stereo::CV_QUADRATIC_INTERPOLATION);
    cv::Mat d16;
    sgbm->compute(grey(ref), grey(shiftedRight(tgt, in.minDisparity)), d16);
    cv::Mat d = fromFixedPoint(d16, 0, in.numDisparities);
    d += in.minDisparity;  // NaN stays NaN
    return d;
  });
}

ParamSpecList censusSgbmSpecs() {
  return {
      oddSpec(kSgBlock, "Descriptor window", 5, 3, 31, "Side of the window the binary descriptor is computed on (odd)."),
      kernelSpec(kSgKernel, 0),
      ParamSpec::integer(kSgP1, "P1", 100, 0, 100000, "Hamming cost",
                         "Penalty for a disparity change of 1 between neighbours (module default 100)."),
      ParamSpec::integer(kSgP2, "P2", 1000, 0, 1000000, "Hamming cost",
                         "Penalty for larger disparity changes (module default 1000). Kept above P1."),
      ParamSpec::integer(kSgUniqueness, "Uniqueness ratio", 5, 0, 100, "%",
                         "Margin by which the best cost must beat the second best (module default 5)."),
      ParamSpec::integer(kSgDisp12, "Left-right tolerance", 1, 0, 1000, "px",
                         "Largest disagreement with the right-to-left match (module default 1)."),
      ParamSpec::integer(kSgSpeckleWindow, "Speckle window", 400, 0, 10000, "px",
                         "Connected regions of at most this many pixels are invalidated (module default 400); 0: off."),
      ParamSpec::integer(kSgSpeckleRange, "Speckle range", 200, 0, 10000, "1/16 px",
                         "Largest disparity step within one speckle region, in 1/16 px (module default 200)."),
  };
}

}  // namespace

MatcherInfo censusBlockMatcher() {
  MatcherInfo m;
  m.id = "census-bm";
  m.label = "Census BM: binary-descriptor block matching (opencv_contrib stereo)";
  m.source = "Zabih & Woodfill, Non-parametric local transforms, ECCV 1994; cv::stereo::StereoBinaryBM";
  m.params = censusBmSpecs();
  m.leftReference = matchCensusBm;
  return m;
}

MatcherInfo censusSgbmMatcher() {
  MatcherInfo m;
  m.id = "census-sgbm";
  m.label = "Census SGBM: binary descriptors + semi-global matching (opencv_contrib stereo)";
  m.source = "Hirschmuller 2008 with census costs (Zabih & Woodfill 1994); cv::stereo::StereoBinarySGBM";
  m.params = censusSgbmSpecs();
  m.leftReference = matchCensusSgbm;
  return m;
}

}  // namespace orchard::stereo::detail
