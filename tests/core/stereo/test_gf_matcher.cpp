// The GF matcher's own parts: the subsampled (fast) guided filter, the
// left-right check read from the left volume, and disparities computed on
// several threads.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/worker_threads.h"
#include "stereo/matchers/guided_filter.h"
#include "stereo/matchers/stereo_matcher.h"
#include "synthetic_pairs.h"

namespace orchard::stereo {
namespace {

using namespace testing_pairs;

cv::Mat smoothGuide(cv::Size size, uint64_t seed) {
  cv::Mat guide(size, CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(guide, cv::RNG::UNIFORM, 0, 1);
  cv::GaussianBlur(guide, guide, cv::Size(7, 7), 2.0);
  return guide;
}

// A crop that keeps the filter's reach around `out` gives the full image's
// values there, whatever the crop's position within the 2 x 2 blocks: the
// blocks follow the image's grid (this is what lets GF work on a trunk's box).
TEST(FastGuidedFilter, CropWithItsReachEqualsTheFullImage) {
  const cv::Mat guide = smoothGuide({90, 70}, 3);
  cv::Mat p(guide.size(), CV_32F);
  cv::RNG(4).fill(p, cv::RNG::UNIFORM, 0, 1);
  const int r = 9, s = 2, reach = detail::ColourGuidedFilter::reach(r, s);
  cv::Mat full;
  detail::ColourGuidedFilter(guide, r, 1e-3, cv::Rect(), s).filter(p, full);
  for (const cv::Point origin : {cv::Point(0, 0), cv::Point(1, 0), cv::Point(0, 1), cv::Point(1, 1)}) {
    const cv::Rect out(origin.x + reach, origin.y + reach, 90 - 2 * reach - 2, 70 - 2 * reach - 2);
    const cv::Rect crop(origin, cv::Size(out.br() + cv::Point(reach, reach) - origin));
    cv::Mat part;
    detail::ColourGuidedFilter(guide(crop), r, 1e-3, out - origin, s, origin).filter(p(crop), part);
    EXPECT_LT(cv::norm(part, full(out), cv::NORM_INF), 1e-5) << "origin " << origin;
  }
}

// Guides smaller than a few blocks, at every phase: every output finite (the
// edge blocks are partial, sometimes one block is both edges).
TEST(FastGuidedFilter, TinyGuidesAtEveryPhase) {
  for (int s = 2; s <= 4; ++s)
    for (int w = 1; w <= 6; ++w)
      for (int px = 0; px < s; ++px) {
        const cv::Mat guide = smoothGuide({w, 3}, 1);
        cv::Mat p(guide.size(), CV_32F, cv::Scalar(0.5)), q;
        detail::ColourGuidedFilter(guide, 9, 1e-3, cv::Rect(), s, cv::Point(px, px % 3)).filter(p, q);
        ASSERT_EQ(q.size(), guide.size());
        EXPECT_TRUE(cv::checkRange(q)) << "s " << s << " width " << w << " phase " << px;
        EXPECT_LT(cv::norm(q - 0.5, cv::NORM_INF), 1e-4) << "a constant input stays constant";
      }
}

// He & Sun's approximation: close to the exact filter on smooth data, and
// the output's edges are the full-resolution guide's, not the blocks'.
TEST(FastGuidedFilter, ApproximatesTheExactFilterAndKeepsFullResolutionEdges) {
  const cv::Mat guide = smoothGuide({80, 60}, 8);
  cv::Mat p;
  cv::cvtColor(guide, p, cv::COLOR_BGR2GRAY);
  cv::Mat exact, fast;
  detail::ColourGuidedFilter(guide, 8, 1e-3).filter(p, exact);
  detail::ColourGuidedFilter(guide, 8, 1e-3, cv::Rect(), 2).filter(p, fast);
  EXPECT_LT(cv::mean(cv::abs(exact - fast))[0], 0.01);

  // A step of the guide at an odd column (inside a 2 x 2 block), the input
  // the same step: the output steps between the same two columns.
  cv::Mat stepGuide(40, 60, CV_32FC3, cv::Scalar(0.2, 0.2, 0.2)), step(40, 60, CV_32F, cv::Scalar(0));
  stepGuide.colRange(31, 60).setTo(cv::Scalar(0.8, 0.8, 0.8));
  step.colRange(31, 60).setTo(1);
  cv::Mat q;
  detail::ColourGuidedFilter(stepGuide, 8, 1e-4, cv::Rect(), 2).filter(step, q);
  EXPECT_LT(q.at<float>(20, 30), 0.05);
  EXPECT_GT(q.at<float>(20, 31), 0.95);
}

// Fraction of `where` that has no disparity (rejected by the check).
double rejected(const cv::Mat& d, const cv::Mat& where) {
  int n = 0, none = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x)
      if (where.at<uchar>(y, x)) ++n, none += !std::isfinite(d.at<float>(y, x));
  return n ? double(none) / n : 0;
}

// The background hidden in the right image (8 px right of the foreground's
// outline) has no true match: both readings of the check reject it and keep
// the rest.
TEST(GfLeftRightCheck, BothRightMapsRejectTheOccludedBandOnly) {
  cv::Mat mask(kH, kW, CV_8U, cv::Scalar(0));
  mask(cv::Rect(60, 20, 40, 80)).setTo(255);
  const Pair p = layeredPair(mask);
  cv::Mat occluded(kH, kW, CV_8U, cv::Scalar(0)), elsewhere(kH, kW, CV_8U, cv::Scalar(0));
  occluded(cv::Rect(102, 25, 5, 70)).setTo(255);  // x - 8 in the foreground, x not: 100..107, inner part
  elsewhere(cv::Rect(30, 25, 25, 70)).setTo(255);
  elsewhere(cv::Rect(65, 25, 30, 70)).setTo(255);
  elsewhere(cv::Rect(115, 25, 25, 70)).setTo(255);
  for (const char* map : {"volume", "right-guided"}) {
    ParamSet params = defaultMatcherParams();
    params.set("gf_fill", 0);
    params.setText("gf_right_map", map);
    const cv::Mat d = matchLeft(matcherById("gf"), input(p.left, p.right), params);
    EXPECT_GT(rejected(d, occluded), 0.8) << map;
    EXPECT_LT(rejected(d, elsewhere), 0.05) << map;
  }
  // A tolerance lets near-agreeing pixels through (sensor noise makes some):
  // fewer rejected, and none that the exact check kept.
  Pair noisy{p.left.clone(), p.right.clone()};
  cv::RNG rng(9);
  for (cv::Mat* image : {&noisy.left, &noisy.right}) {
    cv::Mat n(image->size(), CV_16SC3);
    rng.fill(n, cv::RNG::NORMAL, 0, 12);
    cv::Mat wide;
    image->convertTo(wide, CV_16SC3);
    cv::Mat(wide + n).convertTo(*image, CV_8UC3);
  }
  ParamSet params = defaultMatcherParams();
  params.set("gf_fill", 0);
  const cv::Mat exact = matchLeft(matcherById("gf"), input(noisy.left, noisy.right), params);
  params.set("gf_lr_tolerance", 3);
  const cv::Mat tolerant = matchLeft(matcherById("gf"), input(noisy.left, noisy.right), params);
  const cv::Mat all(kH, kW, CV_8U, cv::Scalar(255));
  EXPECT_LT(rejected(tolerant, all), rejected(exact, all));
  EXPECT_EQ(cv::countNonZero((tolerant != tolerant) & (exact == exact)), 0) << "a pixel the exact check kept was rejected";
}

// Pixels where two maps differ (both without a disparity counts as equal).
int differing(const cv::Mat& a, const cv::Mat& b) {
  int n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      n += !(u == v || (std::isnan(u) && std::isnan(v)));
    }
  return n;
}

// Disparities are shared out among threads and merged in order: the same
// result, bit for bit, on one thread or several, for the whole image and for
// a segment.
TEST(GfThreads, ResultDoesNotDependOnTheThreadCount) {
  cv::Mat mask(kH, kW, CV_8U, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(90, 60), cv::Size(14, 40), 10, 0, 360, cv::Scalar(255), cv::FILLED);
  const Pair p = layeredPair(mask);
  MatchInput segment = input(p.left, p.right);
  segment.referenceMask = mask;
  for (const MatchInput& in : {input(p.left, p.right), segment}) {
    const cv::Mat one = [&] {
      const ScopedWorkerThreads threads(1);
      return matchLeft(matcherById("gf"), in, defaultMatcherParams());
    }();
    const ScopedWorkerThreads threads(4);
    const cv::Mat four = matchLeft(matcherById("gf"), in, defaultMatcherParams());
    EXPECT_EQ(differing(one, four), 0);
  }
}

}  // namespace
}  // namespace orchard::stereo
