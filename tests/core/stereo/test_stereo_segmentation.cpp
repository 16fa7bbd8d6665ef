// ISCC 2019 segmentation stages on hand-made images: each would fail if the
// stage's behaviour (or the reading chosen for it) broke.
#include <gtest/gtest.h>

#include "stereo/trunk_segmentation.h"

using namespace orchard::stereo;

namespace {

cv::Mat greyBar(int width, int x0, int rows = 40, int cols = 384) {
  cv::Mat g(rows, cols, CV_8U, cv::Scalar(200));
  g.colRange(x0, x0 + width).setTo(60);
  return g;
}

const Box* boxOfSize(const std::vector<Box>& boxes, int size) {
  for (const Box& b : boxes)
    if (b.band == 0 && b.size == size) return &b;
  return nullptr;
}

cv::Mat bgrOf(std::initializer_list<cv::Vec3b> pixels) {
  cv::Mat m(1, static_cast<int>(pixels.size()), CV_8UC3);
  int i = 0;
  for (const cv::Vec3b& p : pixels) m.at<cv::Vec3b>(0, i++) = p;
  return m;
}

}  // namespace

TEST(StereoContrastBank, KernelsHaveZeroMeanUnitL1AndAPositiveCentreLobe) {
  for (int s : paperKernelSizes()) {
    const std::vector<float> h = contrastKernel(s, ContrastBankParams::Envelope::Half);
    ASSERT_EQ(h.size(), static_cast<std::size_t>(2 * s + 1));
    double sum = 0, l1 = 0;
    for (float v : h) sum += v, l1 += std::abs(v);
    EXPECT_NEAR(sum, 0, 1e-5);
    EXPECT_NEAR(l1, 1, 1e-5);
    EXPECT_GT(h[s], 0);                    // centre lobe positive (the dark band)
    EXPECT_LT(h[s + (3 * s) / 4], h[s]);   // side lobe lower
  }
}

TEST(StereoContrastBank, DarkBarGivesAValleyOfItsWidthInTheKernelOfItsSize) {
  for (int width : paperKernelSizes()) {
    const int x0 = 150;
    ContrastBankParams p;
    p.kernelScale = 1;
    const std::vector<Box> boxes = valleyBoxes(contrastCurves(greyBar(width, x0), p), ValleyParams{});
    const Box* b = boxOfSize(boxes, width);
    ASSERT_NE(b, nullptr) << "no valley for a bar " << width << " px wide";
    // Centred on the bar; at alpha 0.4 the run under the threshold is about
    // 3/4 of the bar's width.
    EXPECT_NEAR(0.5 * (b->x0 + b->x1), x0 + 0.5 * width, 1.5) << width;
    EXPECT_GE(b->x1 - b->x0, 0.6 * width) << width;
    EXPECT_LE(b->x1 - b->x0, width) << width;
    // A higher alpha accepts a wider valley (Sec. III).
    ValleyParams wide;
    wide.alpha = 0.7;
    const std::vector<Box> wider = valleyBoxes(contrastCurves(greyBar(width, x0), p), wide);
    EXPECT_GT(boxOfSize(wider, width)->x1 - boxOfSize(wider, width)->x0, b->x1 - b->x0);
  }
}

TEST(StereoContrastBank, ImageSidesAreNotDarkValleys) {
  // Zero padding would make both sides look like dark bars; replicate does not.
  ContrastBankParams p;
  const std::vector<Box> boxes = valleyBoxes(contrastCurves(greyBar(30, 180), p), ValleyParams{});
  for (const Box& b : boxes) {
    EXPECT_GT(b.x1, 150) << "valley at " << b.x0 << "-" << b.x1 << " (size " << b.size << ")";
    EXPECT_LT(b.x0, 230) << "valley at " << b.x0 << "-" << b.x1 << " (size " << b.size << ")";
  }
}

TEST(StereoContrastBank, SlicesAreTwentyRowsWithTheRestInTheLast) {
  const std::vector<Band> bands = contrastCurves(cv::Mat(288, 384, CV_8U, cv::Scalar(128)), ContrastBankParams{});
  ASSERT_EQ(bands.size(), 15u);
  EXPECT_EQ(bands[13].rows, 20);
  EXPECT_EQ(bands.back().rows, 8);
  EXPECT_TRUE(valleyBoxes(bands, ValleyParams{}).empty());  // a flat image has no valley
}

TEST(StereoNms, KeepsTheBestOfOverlappingBoxesPerSlice) {
  std::vector<Box> boxes{{100, 140, 0, 20, 22, 50, 0},   // best
                         {105, 145, 0, 20, 44, 40, 0},   // IoU 0.78 with the best: dropped
                         {200, 220, 0, 20, 8, 10, 0},    // elsewhere: kept
                         {104, 144, 20, 20, 22, 5, 1}};  // same columns, another slice: kept
  const std::vector<Box> kept = suppressOverlaps(boxes, NmsParams{});
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].score, 50);
  EXPECT_EQ(kept[1].x0, 200);
  EXPECT_EQ(kept[2].band, 1);
  NmsParams loose;
  loose.iou = 0.9;  // a higher threshold keeps both
  EXPECT_EQ(suppressOverlaps(boxes, loose).size(), 4u);
}

TEST(StereoBrightPoints, DropsPixelsThreeSigmaAboveTheBoxMean) {
  // 20 dark bark pixels (V = 60..79) and one glare pixel (V = 250).
  cv::Mat img(1, 21, CV_8UC3);
  for (int x = 0; x < 20; ++x) img.at<cv::Vec3b>(0, x) = cv::Vec3b(40, 50, static_cast<uchar>(60 + x));
  img.at<cv::Vec3b>(0, 20) = cv::Vec3b(250, 250, 250);
  const BrightResult r = removeBrightPoints(img, {{0, 21, 0, 1, 8, 1, 0}}, BrightParams{});
  // A flat box (sigma 0) loses every pixel, as Eq. 4's strict "<" says
  // (saturated sky is that flat).
  const cv::Mat flat(1, 10, CV_8UC3, cv::Scalar(255, 255, 255));
  EXPECT_EQ(cv::countNonZero(removeBrightPoints(flat, {{0, 10, 0, 1, 8, 1, 0}}, BrightParams{}).kept), 0);
  EXPECT_EQ(cv::countNonZero(r.kept), 20);
  EXPECT_EQ(r.removed.at<uchar>(0, 20), 255);
  EXPECT_EQ(r.kept.at<uchar>(0, 20), 0);
  BrightParams lax;
  lax.k = 10;
  EXPECT_EQ(cv::countNonZero(removeBrightPoints(img, {{0, 21, 0, 1, 8, 1, 0}}, lax).kept), 21);
}

TEST(StereoMadTest, GreenOutliersFailAndTheCombinationMatters) {
  // Grey-brown bark (U = 0) with two bright green grass pixels.
  std::vector<cv::Vec3b> px(30, cv::Vec3b(50, 60, 70));
  for (int i = 0; i < 30; ++i)
    px[i] = cv::Vec3b(static_cast<uchar>(45 + i % 7), static_cast<uchar>(55 + i % 5), static_cast<uchar>(66 + i % 9));
  // Two grass pixels as bright as the bark (the V test passes them) but green.
  px[10] = cv::Vec3b(30, 70, 40);  // B G R
  px[20] = cv::Vec3b(25, 71, 38);
  cv::Mat img(1, 30, CV_8UC3);
  for (int i = 0; i < 30; ++i) img.at<cv::Vec3b>(0, i) = px[i];
  const cv::Mat all(1, 30, CV_8U, cv::Scalar(255));
  MadParams andP;  // default: AND
  const cv::Mat rejAnd = madRejects(img, all, andP);
  EXPECT_EQ(rejAnd.at<uchar>(0, 10), 255);
  EXPECT_EQ(rejAnd.at<uchar>(0, 20), 255);
  EXPECT_EQ(cv::countNonZero(rejAnd), 2);
  // OR as printed: the brightness test passes them, so nothing goes.
  MadParams orP;
  orP.combine = MadParams::Combine::Or;
  EXPECT_EQ(cv::countNonZero(madRejects(img, all, orP)), 0);
  // Only the mask's pixels are tested.
  cv::Mat some = all.clone();
  some.at<uchar>(0, 10) = 0;
  EXPECT_EQ(madRejects(img, some, andP).at<uchar>(0, 10), 0);
}

TEST(StereoSkyTest, DiscardsBrightBlueSkyAndKeepsBarkUnderTheRecheckReading) {
  // B G R: bright sky (B > G > R), grey bark, brown bark, green grass, dark
  // olive bark (hue 75 deg = 0.21 > V = 0.20).
  const cv::Mat img = bgrOf({{235, 180, 120}, {90, 90, 90}, {40, 60, 90}, {40, 150, 60}, {30, 50, 45}});
  const cv::Mat recheck = skyDiscard(img, SkyParams{});
  EXPECT_EQ(recheck.at<uchar>(0, 0), 255);  // sky: discarded
  EXPECT_EQ(recheck.at<uchar>(0, 1), 0);
  EXPECT_EQ(recheck.at<uchar>(0, 2), 0);
  EXPECT_EQ(recheck.at<uchar>(0, 3), 0);
  EXPECT_EQ(recheck.at<uchar>(0, 4), 0);
  // Eq. 11 as printed discards the olive bark too: T0 = 1 but H > V, so
  // [T0 != [H > V]] fails.
  SkyParams literal;
  literal.reading = SkyParams::Reading::Literal;
  const cv::Mat lit = skyDiscard(img, literal);
  EXPECT_EQ(lit.at<uchar>(0, 4), 255);
  EXPECT_EQ(lit.at<uchar>(0, 1), 0);
  SkyParams off;
  off.reading = SkyParams::Reading::Off;
  EXPECT_EQ(cv::countNonZero(skyDiscard(img, off)), 0);
}

TEST(StereoVerticalContinuity, CutsGrassBlobsAndKeepsATrunkReachingTheBorderRow) {
  cv::Mat mask = cv::Mat::zeros(100, 100, CV_8U);
  mask(cv::Rect(40, 0, 12, 80)).setTo(255);   // trunk from the top to its base at row 80
  mask(cv::Rect(5, 70, 20, 15)).setTo(255);   // grass blob below the border, not under the trunk
  mask(cv::Rect(52, 60, 15, 10)).setTo(255);  // grass touching the trunk's side
  ContinuityParams p;  // gamma 0.4: border row 40
  const cv::Mat out = verticalContinuity(mask, p);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(5, 70, 20, 15))), 0);    // blob gone
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(52, 60, 15, 10))), 0);   // side grass gone (columns not continuous)
  EXPECT_GT(cv::countNonZero(out(cv::Rect(40, 40, 12, 40))), 12 * 40 * 9 / 10);  // trunk kept to its base
  EXPECT_EQ(cv::countNonZero(out.rowRange(0, 40)), cv::countNonZero(mask.rowRange(0, 40)));  // above: unchanged
  // Components let the side grass stay (it touches the trunk).
  p.mode = ContinuityParams::Mode::Components;
  EXPECT_GT(cv::countNonZero(verticalContinuity(mask, p)(cv::Rect(52, 60, 15, 10))), 100);
}

TEST(StereoSegmentation, FindsTheTrunkOfASimpleScene) {
  // Sky above, grass below row 130, a dark trunk 40 px wide from the top to row 230.
  cv::Mat img(288, 384, CV_8UC3);
  for (int y = 0; y < 288; ++y)
    for (int x = 0; x < 384; ++x)
      img.at<cv::Vec3b>(y, x) = y < 130 ? cv::Vec3b(235, 190, 140) : cv::Vec3b(static_cast<uchar>(40 + (x * 7 + y * 3) % 20), 130, 70);
  // Bark with texture: a perfectly flat box has sigma 0 and Eq. 4 drops all of it.
  for (int y = 0; y < 230; ++y)
    for (int x = 170; x < 210; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(40 + (x * 13 + y * 7) % 11), 55, static_cast<uchar>(60 + (x * 5 + y * 11) % 9));
  const Segmentation s = segmentTrunk(img, SegmentationParams{});
  const cv::Rect trunk(170, 0, 40, 230);
  const int inside = cv::countNonZero(s.mask(trunk));
  EXPECT_GT(inside, 0.7 * trunk.area());
  EXPECT_LT(cv::countNonZero(s.mask) - inside, 0.1 * trunk.area());
  EXPECT_EQ(s.borderRow, 115);
}
