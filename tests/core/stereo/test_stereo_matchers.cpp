// Stereo matchers (core/stereo/matchers) on synthetic pairs whose disparity
// is known exactly: seeded random texture, the right image the left one
// shifted (constant disparity) or resampled (slanted plane).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "stereo/matchers/guided_filter.h"
#include "stereo/matchers/stereo_matcher.h"
#include "synthetic_pairs.h"

namespace orchard::stereo {
namespace {

using namespace testing_pairs;




// right(x) = left(x + d): the left pixel x shows what the right one shows at
// x - d. `noise`: independent Gaussian sensor noise per image, grey levels.
Pair constantPair(int d = kD, uint64_t seed = 7, double noise = 0) {
  const cv::Mat t = texture(kW + d, kH, seed);
  Pair p{t.colRange(0, kW).clone(), t.colRange(d, kW + d).clone()};
  if (noise > 0) {
    cv::RNG rng(seed + 1);
    for (cv::Mat* image : {&p.left, &p.right}) {
      cv::Mat n(image->size(), CV_32FC3), f;
      rng.fill(n, cv::RNG::NORMAL, 0, noise);
      image->convertTo(f, CV_32F);
      f += n;
      f.convertTo(*image, CV_8U);
    }
  }
  return p;
}

// cv::stereo::StereoBinaryBM rejects exact (zero-cost) matches, which a
// noise-free shift is made of: it is tested on a realistically noisy pair.
double noiseFor(const std::string& id) { return id == "census-bm" ? 4.0 : 0.0; }

// Left disparity a + b x: the right image is the left one resampled so that
// right(x - (a + b x)) = left(x).
Pair slantedPair(double a, double b, cv::Mat& truth) {
  const cv::Mat left = texture(kW, kH, 11);
  cv::Mat mapX(kH, kW, CV_32F), mapY(kH, kW, CV_32F);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      mapX.at<float>(y, x) = static_cast<float>((x + a) / (1 - b));
      mapY.at<float>(y, x) = static_cast<float>(y);
    }
  cv::Mat right;
  cv::remap(left, right, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  truth.create(kH, kW, CV_32F);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) truth.at<float>(y, x) = static_cast<float>(a + b * x);
  return {left, right};
}

// Fraction of `region`'s pixels with |D - truth| <= tol (NaN counts as wrong).
double fractionWithin(const cv::Mat& d, const cv::Mat& truth, const cv::Mat& region, double tol) {
  int n = 0, good = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      if (!region.at<uchar>(y, x)) continue;
      ++n;
      const float v = d.at<float>(y, x);
      if (std::isfinite(v) && std::abs(v - truth.at<float>(y, x)) <= tol) ++good;
    }
  return n ? static_cast<double>(good) / n : 0.0;
}

cv::Mat rectMask(const cv::Rect& r) {
  cv::Mat m(kH, kW, CV_8U, cv::Scalar(0));
  m(r).setTo(255);
  return m;
}

cv::Mat constant(float v) { return cv::Mat(kH, kW, CV_32F, cv::Scalar(v)); }

// Left interior: pixels whose match exists and whose windows stay inside.
const cv::Rect kLeftInterior(kD + 20, 20, kW - kD - 40, kH - 40);
// Right interior: right pixel x matches left x + d.
const cv::Rect kRightInterior(20, 20, kW - kD - 40, kH - 40);


// Honest per-matcher expectations on clean texture: the fraction of the
// interior within 1 px. LO's rows are independent and SB's segments follow
// texture blobs, so they get a little slack.
double expectedFraction(const std::string& id) {
  if (id == "lo" || id == "sb") return 0.85;
  return 0.90;
}

std::vector<std::string> denseIds() {
  std::vector<std::string> ids;
  for (const std::string& id : matcherIds())
    if (id != "centroid") ids.push_back(id);  // centroid needs segment masks
  return ids;
}

std::string paramName(const testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

class EachMatcher : public testing::TestWithParam<std::string> {};

TEST_P(EachMatcher, RecoversConstantDisparityLeftReference) {
  const Pair p = constantPair(kD, 7, noiseFor(GetParam()));
  const MatcherInfo& m = matcherById(GetParam());
  const cv::Mat d = matchLeft(m, input(p.left, p.right), defaultMatcherParams());
  ASSERT_EQ(d.type(), CV_32F);
  ASSERT_EQ(d.size(), p.left.size());
  EXPECT_GE(fractionWithin(d, constant(kD), rectMask(kLeftInterior), 1.0), expectedFraction(GetParam()));
}

TEST_P(EachMatcher, RightReferenceGivesPositiveRightDisparity) {
  const Pair p = constantPair(kD, 7, noiseFor(GetParam()));
  const MatcherInfo& m = matcherById(GetParam());
  MatchInput in = input(p.right, p.left);
  in.referenceMask = rectMask(kRightInterior);  // also keeps the slow matchers quick
  const cv::Mat d = matchRight(m, in, defaultMatcherParams());
  EXPECT_GE(fractionWithin(d, constant(kD), rectMask(kRightInterior), 1.0), expectedFraction(GetParam()));
}

TEST_P(EachMatcher, MaskRestrictsOutput) {
  const Pair p = constantPair(kD, 7, noiseFor(GetParam()));
  cv::Mat mask(kH, kW, CV_8U, cv::Scalar(0));
  cv::circle(mask, cv::Point(95, 60), 25, cv::Scalar(255), cv::FILLED);
  MatchInput in = input(p.left, p.right);
  in.referenceMask = mask;
  const cv::Mat d = matchLeft(matcherById(GetParam()), in, defaultMatcherParams());
  int outside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (!mask.at<uchar>(y, x) && !std::isnan(d.at<float>(y, x))) ++outside;
  EXPECT_EQ(outside, 0) << "disparities outside the mask";
  EXPECT_GE(fractionWithin(d, constant(kD), mask, 1.0), expectedFraction(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Matchers, EachMatcher, testing::ValuesIn(denseIds()), paramName);

// A low-contrast foreground at disparity 12 inside `mask` over a
// high-contrast background at disparity 20: windows at the mask's edge are
// dominated by the background, so what a matcher sees beyond the mask
// visibly changes its answer there.

// The local matchers compute on the mask's boxes grown by their reach: on
// the mask, the result must be exactly the full image's.
class LocalMatcher : public testing::TestWithParam<std::string> {};

TEST_P(LocalMatcher, MaskedResultEqualsFullImageResult) {
  cv::Mat mask(kH, kW, CV_8U, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(90, 60), cv::Size(14, 40), 10, 0, 360, cv::Scalar(255), cv::FILLED);
  const Pair p = layeredPair(mask);
  mask.at<uchar>(3, 150) = 255;  // a stray pixel far away: its own work box, near the border
  ParamSet params = defaultMatcherParams();
  params.set("gf_lr_check", 0);  // the fill looks at its neighbourhood: compare the filter itself
  const MatcherInfo& m = matcherById(GetParam());
  const cv::Mat full = matchLeft(m, input(p.left, p.right), params);
  MatchInput in = input(p.left, p.right);
  in.referenceMask = mask;
  const cv::Mat masked = matchLeft(m, in, params);
  int differ = 0, background = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      if (full.at<float>(y, x) != masked.at<float>(y, x)) ++differ;
      if (std::abs(full.at<float>(y, x) - 20) <= 1) ++background;
    }
  EXPECT_EQ(differ, 0);
  // The scene does what it is for: the background reaches into the mask.
  EXPECT_GT(background, 0) << "no pixel of the mask sees the background";
}

INSTANTIATE_TEST_SUITE_P(Matchers, LocalMatcher, testing::Values("fw", "sw", "gf", "bl", "bl-nospatial"), paramName);

// A plane slanted in x: window matchers assume fronto-parallel windows, but
// 0.05 px per px is well within their reach.
class SlantedMatcher : public testing::TestWithParam<std::string> {};

TEST_P(SlantedMatcher, FollowsSlantedPlane) {
  cv::Mat truth;
  const Pair p = slantedPair(8.0, 0.05, truth);  // 8 px at the left edge to 16 at the right
  const cv::Mat d = matchLeft(matcherById(GetParam()), input(p.left, p.right), defaultMatcherParams());
  const cv::Rect interior(30, 20, kW - 50, kH - 40);
  EXPECT_GE(fractionWithin(d, truth, rectMask(interior), 1.0), 0.90);
  // And not by luck of a constant: both ends are right.
  EXPECT_GE(fractionWithin(d, truth, rectMask(cv::Rect(30, 20, 20, kH - 40)), 1.0), 0.85);
  EXPECT_GE(fractionWithin(d, truth, rectMask(cv::Rect(kW - 40, 20, 20, kH - 40)), 1.0), 0.85);
}

INSTANTIATE_TEST_SUITE_P(Matchers, SlantedMatcher, testing::Values("fw", "sw", "gf", "bl", "sgbm"), paramName);

// Pitfall 11: OpenCV's BM/SGBM leave the leftmost minDisparity +
// numDisparities columns invalid. Padding must give them disparities.
class PaddedMatcher : public testing::TestWithParam<std::string> {};

TEST_P(PaddedMatcher, RegionNearLeftBorderGetsDisparity) {
  const Pair p = constantPair(kD, 7, noiseFor(GetParam()));
  MatchInput in = input(p.left, p.right);
  // Columns 2..29: inside numDisparities (32) of the left border.
  in.referenceMask = rectMask(cv::Rect(2, 10, 28, kH - 20));
  const cv::Mat d = matchLeft(matcherById(GetParam()), in, defaultMatcherParams());
  // Pixels left of x = d have no match at all; those right of it must get one.
  const cv::Rect matchable(kD + 2, 10, 30 - kD - 2, kH - 20);
  EXPECT_GE(fractionWithin(d, constant(kD), rectMask(matchable), 1.0), 0.85);
}

TEST_P(PaddedMatcher, RegionNearRightBorderGetsRightReferenceDisparity) {
  // Mirrored for the right reference, the right border becomes the left one.
  const Pair p = constantPair(kD, 7, noiseFor(GetParam()));
  MatchInput in = input(p.right, p.left);
  const cv::Rect nearBorder(kW - 30, 10, 28, kH - 20);
  in.referenceMask = rectMask(nearBorder);
  const cv::Mat d = matchRight(matcherById(GetParam()), in, defaultMatcherParams());
  // Right pixels x with x + d inside the left image.
  const cv::Rect matchable(kW - 30, 10, 30 - kD - 2, kH - 20);
  EXPECT_GE(fractionWithin(d, constant(kD), rectMask(matchable), 1.0), 0.85);
}

INSTANTIATE_TEST_SUITE_P(Matchers, PaddedMatcher, testing::Values("bm", "sgbm", "sgbm-3way", "census-bm", "census-sgbm"),
                         paramName);

TEST(CentroidMatcher, GivesTheExactShiftOfTheTwoMasks) {
  const Pair p = constantPair();
  const cv::Rect trunkLeft(70, 10, 24, 100);
  const cv::Rect trunkRight = trunkLeft - cv::Point(17, 0);  // left x - right x = 17
  MatchInput in = input(p.left, p.right);
  in.referenceMask = rectMask(trunkLeft);
  in.targetMask = rectMask(trunkRight);
  const MatcherInfo& m = matcherById("centroid");
  const cv::Mat d = matchLeft(m, in, defaultMatcherParams());
  EXPECT_EQ(fractionWithin(d, constant(17), in.referenceMask, 0.0), 1.0);
  EXPECT_EQ(cv::countNonZero(d == d), trunkLeft.area());  // NaN off the segment

  // The right reference: its own segment, still +17.
  MatchInput right = input(p.right, p.left);
  right.referenceMask = in.targetMask;
  right.targetMask = in.referenceMask;
  const cv::Mat dr = matchRight(m, right, defaultMatcherParams());
  EXPECT_EQ(fractionWithin(dr, constant(17), right.referenceMask, 0.0), 1.0);
}

TEST(CentroidMatcher, AStrayPieceOfOneMaskDoesNotMoveTheTrunksShift) {
  const Pair p = constantPair();
  MatchInput in = input(p.left, p.right);
  in.referenceMask = rectMask(cv::Rect(70, 10, 24, 100));
  in.targetMask = rectMask(cv::Rect(53, 10, 24, 100));  // shift 17
  cv::rectangle(in.targetMask, cv::Rect(140, 100, 10, 10), cv::Scalar(255), cv::FILLED);  // grass tuft far right
  const cv::Mat d = matchLeft(matcherById("centroid"), in, defaultMatcherParams());
  EXPECT_FLOAT_EQ(d.at<float>(50, 80), 17.f);
}

TEST(CentroidMatcher, RoundsOnlyWhenAsked) {
  const Pair p = constantPair();
  MatchInput in = input(p.left, p.right);
  in.referenceMask = rectMask(cv::Rect(70, 10, 24, 100));  // mean x 81.5
  in.targetMask = rectMask(cv::Rect(50, 10, 25, 100));     // mean x 62: shift 19.5
  ParamSet params = defaultMatcherParams();
  params.set("centroid_round", 0);
  const cv::Mat exact = matchLeft(matcherById("centroid"), in, params);
  EXPECT_FLOAT_EQ(exact.at<float>(50, 80), 19.5f);
  params.set("centroid_round", 1);
  const cv::Mat rounded = matchLeft(matcherById("centroid"), in, params);
  EXPECT_FLOAT_EQ(rounded.at<float>(50, 80), 20.0f);
}

TEST(CentroidMatcher, NeedsBothMasks) {
  const Pair p = constantPair();
  MatchInput in = input(p.left, p.right);
  in.referenceMask = rectMask(cv::Rect(70, 10, 24, 100));
  EXPECT_THROW(matchLeft(matcherById("centroid"), in, defaultMatcherParams()), Error);
}

TEST(MatcherRegistry, UnknownIdIsAParamErrorNamingIt) {
  try {
    matcherById("nope");
    FAIL() << "no exception";
  } catch (const ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nope"), std::string::npos) << what;
    EXPECT_NE(what.find("sgbm-3way"), std::string::npos) << "lists the ids: " << what;
  }
}

TEST(MatcherRegistry, HasThePaperRowsAndTheOpenCvMatchers) {
  const std::vector<std::string> want = {"fw", "sw", "lo", "bl", "bl-nospatial", "gf", "sb", "centroid",
                                         "bm", "sgbm", "sgbm-3way", "census-bm", "census-sgbm"};
  EXPECT_EQ(matcherIds(), want);
  const std::set<std::string> paper = {"fw", "sw", "lo", "bl", "bl-nospatial", "gf", "sb", "centroid"};
  for (const MatcherInfo& m : matchers()) {
    EXPECT_EQ(m.inPaper, paper.count(m.id) == 1) << m.id;
    EXPECT_FALSE(m.label.empty()) << m.id;
    EXPECT_FALSE(m.source.empty()) << m.id;
    EXPECT_TRUE(m.leftReference) << m.id;
  }
}

TEST(MatcherRegistry, EveryParameterIsPrefixedAndDescribed) {
  std::set<std::string> keys;
  for (const MatcherInfo& m : matchers()) {
    std::string prefix = m.id + "_";
    std::replace(prefix.begin(), prefix.end(), '-', '_');
    for (const ParamSpec& s : m.params) {
      EXPECT_EQ(s.key.rfind(prefix, 0), 0u) << s.key;
      EXPECT_TRUE(keys.insert(s.key).second) << "described twice: " << s.key;
      EXPECT_FALSE(s.label.empty()) << s.key;
      EXPECT_FALSE(s.help.empty()) << s.key;
      EXPECT_GT(s.step, 0) << s.key;
      if (s.type == ParamType::Int || s.type == ParamType::Real) {
        EXPECT_FALSE(s.unit.empty()) << s.key;
        EXPECT_LT(s.minValue, s.maxValue) << s.key;
      }
    }
  }
  const ParamSet defaults = defaultMatcherParams();
  for (const std::string& k : keys) EXPECT_TRUE(defaults.has(k)) << k;
  EXPECT_EQ(allMatcherParamSpecs().size(), keys.size());
}

TEST(MatcherRegistry, EvenWindowIsAParamErrorNamingTheKey) {
  const Pair p = constantPair();
  ParamSet params = defaultMatcherParams();
  params.set("fw_window", 8);
  try {
    matchLeft(matcherById("fw"), input(p.left, p.right), params);
    FAIL() << "no exception";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("fw_window"), std::string::npos) << e.what();
  }
}

TEST(MatcherRegistry, RefusesPairsOfDifferentSizes) {
  const Pair p = constantPair();
  EXPECT_THROW(matchLeft(matcherById("fw"), input(p.left, p.right.colRange(0, kW - 1).clone()),
                         defaultMatcherParams()),
               Error);
}

TEST(MatcherRegistry, LeavesTheCallersImagesUntouched) {
  const Pair p = constantPair();
  const cv::Mat left = p.left.clone(), right = p.right.clone();
  for (const char* id : {"gf", "sb", "fw", "sgbm"}) {
    MatchInput in = input(p.left, p.right);
    in.referenceMask = rectMask(kLeftInterior);
    in.targetMask = rectMask(kRightInterior);
    matchLeft(matcherById(id), in, defaultMatcherParams());
    matchRight(matcherById(id), input(p.right, p.left), defaultMatcherParams());
    EXPECT_EQ(cv::norm(left, p.left, cv::NORM_INF), 0) << id;
    EXPECT_EQ(cv::norm(right, p.right, cv::NORM_INF), 0) << id;
  }
}

TEST(NumDisparitiesFor, CoversTheLargestDisparityWithRoom) {
  EXPECT_EQ(numDisparitiesFor(89), 112);  // pair i1 of the ISCC data
  EXPECT_EQ(numDisparitiesFor(48), 64);
  EXPECT_EQ(numDisparitiesFor(99), 128);
  EXPECT_EQ(numDisparitiesFor(0), 16);
  EXPECT_EQ(numDisparitiesFor(-3), 16);
  EXPECT_EQ(numDisparitiesFor(std::nan("")), 16);
}

// The guided filter the GF matcher uses, against a direct double-precision
// implementation of He et al.'s colour guided filter (same reflected borders).
TEST(ColourGuidedFilter, MatchesHeEtAlsFormula) {
  cv::Mat guide(40, 50, CV_32FC3), p(40, 50, CV_32F);
  cv::RNG rng(5);
  rng.fill(guide, cv::RNG::UNIFORM, 0, 1);
  rng.fill(p, cv::RNG::UNIFORM, 0, 1);
  cv::GaussianBlur(guide, guide, cv::Size(5, 5), 1.5);
  const int r = 4;
  const double eps = 1e-3;
  const auto box = [r](const cv::Mat& m) {
    cv::Mat o;
    cv::boxFilter(m, o, CV_64F, cv::Size(2 * r + 1, 2 * r + 1), cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
    return o;
  };
  cv::Mat gd, pd;
  guide.convertTo(gd, CV_64F);
  p.convertTo(pd, CV_64F);
  std::vector<cv::Mat> I;
  cv::split(gd, I);
  const cv::Mat mp = box(pd);
  cv::Mat mI[3], cov[3], var[3][3], a[3];
  for (int i = 0; i < 3; ++i) mI[i] = box(I[i]), cov[i] = box(I[i].mul(pd)) - mI[i].mul(mp);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) var[i][j] = box(I[i].mul(I[j])) - mI[i].mul(mI[j]);
  for (int i = 0; i < 3; ++i) a[i] = cv::Mat(p.size(), CV_64F);
  for (int y = 0; y < p.rows; ++y)
    for (int x = 0; x < p.cols; ++x) {
      cv::Matx33d S;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) S(i, j) = var[i][j].at<double>(y, x) + (i == j ? eps : 0);
      const cv::Vec3d ax = S.inv() * cv::Vec3d(cov[0].at<double>(y, x), cov[1].at<double>(y, x), cov[2].at<double>(y, x));
      for (int i = 0; i < 3; ++i) a[i].at<double>(y, x) = ax[i];
    }
  const cv::Mat b = mp - a[0].mul(mI[0]) - a[1].mul(mI[1]) - a[2].mul(mI[2]);
  const cv::Mat q = box(a[0]).mul(I[0]) + box(a[1]).mul(I[1]) + box(a[2]).mul(I[2]) + box(b);

  cv::Mat mine;
  detail::ColourGuidedFilter(guide, r, eps).filter(p, mine);
  cv::Mat mine64;
  mine.convertTo(mine64, CV_64F);
  EXPECT_LT(cv::norm(mine64, q, cv::NORM_INF), 1e-4);

  // Restricted to a sub-rectangle, the same values there.
  const cv::Rect out(10, 8, 20, 15);
  cv::Mat part;
  detail::ColourGuidedFilter(guide, r, eps, out).filter(p, part);
  EXPECT_LT(cv::norm(part, mine(out), cv::NORM_INF), 1e-5);
}

}  // namespace
}  // namespace orchard::stereo
