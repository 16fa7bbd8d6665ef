// The apple pipeline on the GRAP Azure Kinect frames (26 caliper-measured apples
// + 2 reference balls per frame) and the PCL grabber frame as an RGB-D input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "apples/apple_batch.h"
#include "apples/apple_inputs.h"
#include "apples/grap_truth.h"
#include "realdata.h"
#include "rgbd/rgbd_io.h"

using namespace orchard;
using namespace orchard::apples;

namespace {

const char* kGrap = "grap-azurekinect-apples";
const char* kStems[] = {"20210927_121804_k_r2_e_000_150_138_2_0", "20210927_123505_k_r2_e_000_150_138_2_0"};

// Diameter of a reference ball from its mask silhouette: the disc of area A
// has radius sqrt(A/pi) pixels = f R / sqrt(zc^2 - R^2), zc = nearest depth + R.
double ballDiameterFromMask(const RgbdFrame& f, const cv::Mat& mask, const AppleTruth& t, double focal) {
  int area = 0;
  std::vector<std::uint16_t> z;
  for (int v = static_cast<int>(t.box->v0); v <= static_cast<int>(t.box->v1); ++v)
    for (int u = static_cast<int>(t.box->u0); u <= static_cast<int>(t.box->u1); ++u)
      if (mask.at<std::uint8_t>(v, u)) {
        ++area;
        if (const std::uint16_t d = f.depth.at<std::uint16_t>(v, u)) z.push_back(d);
      }
  if (z.empty()) return NAN;
  std::sort(z.begin(), z.end());
  const double zNear = z[z.size() / 50] * f.intrinsics.depthUnitM;  // 2nd percentile: the front of the ball
  const double rPx = std::sqrt(area / M_PI);
  double R = 0.05;
  for (int i = 0; i < 50; ++i) {
    const double zc = zNear + R;
    R = rPx * std::sqrt(zc * zc - R * R) / focal;
  }
  return 2 * R;
}

// Both GRAP frames with their truth.
std::vector<AppleBatchInput> grapInputs(const std::string& dir) {
  std::vector<AppleBatchInput> inputs;
  for (const char* stem : kStems) {
    AppleInputFiles in;
    in.frame = dir + "/" + stem + "_C.png";
    inputs.push_back(loadAppleInput(in));
  }
  return inputs;
}

}  // namespace

// The README leaves the focal length open: 1040 px ("calibrated") or the
// factory 917 px. The balls' silhouettes decide: with 1040 both balls come
// out within 10 % (the mask outline is drawn slightly inside the ball, so both
// read a little small); with 917 the 120 mm ball reads over 10 % too large,
// which no inside-drawn outline can explain. intrinsics.json (1040) stays.
TEST(RealDataApples, ReferenceBallsChooseTheFocalLength) {
  ORCHARD_REQUIRE_DATA(dir, kGrap);
  for (const char* stem : kStems) {
    AppleInputFiles in;
    in.frame = dir + "/" + stem + "_C.png";
    const AppleBatchInput input = loadAppleInput(in);
    ASSERT_TRUE(input.frame.rgbd);
    EXPECT_EQ(input.frame.rgbd->intrinsics.fx, 1040);
    const RgbdFrame& f = *input.frame.rgbd;
    const cv::Mat mask = cv::imread(dir + "/" + stem + "_C_mask.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(mask.empty());
    ASSERT_TRUE(input.truth);
    int balls = 0;
    for (const auto& t : *input.truth) {
      if (t.kind != "ball") continue;
      ++balls;
      const double d1040 = ballDiameterFromMask(f, mask, t, 1040), d917 = ballDiameterFromMask(f, mask, t, 917);
      std::printf("%s %s (%.0f mm): %.1f mm at f = 1040, %.1f mm at f = 917\n", stem, t.id.c_str(), 1000 * t.diameter,
                  1000 * d1040, 1000 * d917);
      EXPECT_LT(std::fabs(d1040 / t.diameter - 1), 0.10) << t.id;
      if (t.diameter > 0.1) {
        EXPECT_GT(d917 / t.diameter - 1, 0.10) << t.id;
      }
    }
    EXPECT_EQ(balls, 2);
  }
}

TEST(RealDataApples, GrapFramesDetectFourFifthsOfTheLabelledApples) {
  ORCHARD_REQUIRE_DATA(dir, kGrap);
  const std::vector<AppleBatchInput> inputs = grapInputs(dir);
  for (const auto& input : inputs) {
    ASSERT_TRUE(input.truth);
    EXPECT_FALSE(input.truthExhaustive);  // GRAP labels 26 of the tree's apples
    EXPECT_EQ(input.truth->size(), 28u);  // 26 apples + 2 balls
  }
  const ParamSet params = applePipeline().defaultParams();
  const AppleBatchResult r = runAppleBatch(inputs, params, 1, AppleEvalOptions{});
  ASSERT_EQ(r.frames.size(), 2u);
  for (const auto& f : r.frames) {
    ASSERT_TRUE(f.evaluation);
    const AppleGroupStats& all = f.evaluation->all();
    std::printf("%s: TPR %d/%d = %.1f %%, diameter error %.1f +- %.1f mm (n = %zu), %d unlabelled detections, %.1f ms\n",
                f.name.c_str(), all.truePositives, all.truths, 100 * all.tpr(), 1000 * mean(all.dd),
                1000 * correctedStd(all.dd), all.dd.size(), f.evaluation->unlabelled,
                f.results["timings_ms"]["total"].get<double>());
    EXPECT_EQ(all.truths, 26);
    EXPECT_GE(all.tpr(), 0.8) << f.name;
    EXPECT_LT(std::fabs(mean(all.dd)), 0.010) << f.name;
    EXPECT_TRUE(std::isnan(f.evaluation->fpr()));  // partial labels: FPR undefined
  }
  ASSERT_TRUE(r.total);
  std::printf("%s", appleEvaluationMarkdown(*r.total, "GRAP, both frames").c_str());
  EXPECT_GE(r.total->groups[0].tpr(), 0.8);  // fully visible apples
}

// Issue 12's bar for the GRAP frames: TPR >= 0.85 and the diameter error
// within |mean| <= 5 mm, s <= 10 mm over both frames' matched apples. Stage 5's
// sphere alone (the paper's reading, `diameter_from = sphere`) scatters by
// about 15 mm on this Azure Kinect depth: the fit sees only the cap that the
// 3 mm chain keeps (apple_silhouette.h), so it is printed beside ours and
// asserted to scatter more.
TEST(RealDataApples, GrapDiametersFromTheSilhouette) {
  ORCHARD_REQUIRE_DATA(dir, kGrap);
  const std::vector<AppleBatchInput> inputs = grapInputs(dir);
  ParamSet params = applePipeline().defaultParams();
  const AppleBatchResult ours = runAppleBatch(inputs, params, 1, AppleEvalOptions{});
  params.setText("diameter_from", "sphere");
  const AppleBatchResult sphere = runAppleBatch(inputs, params, 1, AppleEvalOptions{});
  ASSERT_TRUE(ours.total && sphere.total);
  const AppleGroupStats& all = ours.total->all();
  const AppleGroupStats& paper = sphere.total->all();
  for (std::size_t g = 0; g < ours.total->groups.size(); ++g) {
    const AppleGroupStats& a = ours.total->groups[g];
    const AppleGroupStats& b = sphere.total->groups[g];
    if (a.dd.empty()) continue;
    std::printf("GRAP %-18s n %2zu: silhouette %+5.1f +- %4.1f mm, sphere %+5.1f +- %4.1f mm\n", a.name.c_str(),
                a.dd.size(), 1000 * mean(a.dd), 1000 * correctedStd(a.dd), 1000 * mean(b.dd), 1000 * correctedStd(b.dd));
  }
  EXPECT_EQ(all.truths, 52);
  EXPECT_GE(all.tpr(), 0.85);
  EXPECT_EQ(all.truePositives, paper.truePositives);  // stage 7 moves no apple
  EXPECT_LE(std::fabs(mean(all.dd)), 0.005);
  EXPECT_LE(correctedStd(all.dd), 0.010);
  EXPECT_LE(correctedStd(ours.total->groups[0].dd), 0.007);  // fully visible: 5.1 mm
  EXPECT_GT(correctedStd(paper.dd), correctedStd(all.dd) + 0.003);
}

// The PCL grabber frame (colour PCD + depth TIFF + grabber XML) reads as an
// RGB-D frame whose cloud matches the PCD's own points.
TEST(RealDataApples, PclGrabberFrameIsAnRgbdFrame) {
  ORCHARD_REQUIRE_DATA(dir, "pcl-testdata/grabber_frame");
  const std::string pcd = dir + "/frame_20121214T142255.814212.pcd";
  const RgbdPaths p = findRgbdCompanions(pcd);
  EXPECT_EQ(p.depth, dir + "/frame_20121214T142255.814212_depth.tiff");
  EXPECT_EQ(p.intrinsics, dir + "/frame_20121214T142255.814212.xml");
  AppleInputFiles in;
  in.frame = pcd;
  const AppleBatchInput input = loadAppleInput(in);
  ASSERT_TRUE(input.frame.rgbd);
  const RgbdFrame& f = *input.frame.rgbd;
  EXPECT_EQ(f.color.cols, 640);
  EXPECT_EQ(f.depth.rows, 480);
  EXPECT_EQ(f.intrinsics.fx, 525);
  EXPECT_EQ(f.intrinsics.width, 640);  // taken from the images
  // The colour-image reading of the same frame agrees (rgb TIFF vs the PCD's rgb).
  const RgbdFrame viaTiff = readRgbdFrame(dir + "/frame_20121214T142255.814212_rgb.tiff", p.depth, p.intrinsics);
  EXPECT_EQ(viaTiff.color.size(), f.color.size());
  AppleFrame frame;
  frame.setRgbd(input.frame.rgbd);
  const std::size_t finite = frame.cloud->countFinite();
  EXPECT_GT(finite, 0.8 * 640 * 480);  // README: 88.4 % of the depth is non-zero
  // The pipeline runs on it (an office scene: few or no apples, but no error).
  EXPECT_NO_THROW(applePipeline().run(applePipeline().defaultParams(), frame));
}
