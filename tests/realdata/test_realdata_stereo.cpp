// The stereo pipeline (ISCC 2019) on the paper's own 11 pairs and the
// matchers on Middlebury 2003 cones and teddy. Fixed parameters throughout:
// no per-image choice against the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "framework/pipeline_interface.h"
#include "realdata.h"
#include "registry/pipelines.h"
#include "stereo/matchers/stereo_matcher.h"
#include "io/disparity_io.h"
#include "stereo/stereo_eval.h"
#include "stereo/stereo_score_columns.h"

using namespace orchard;
using namespace orchard::stereo;

namespace {

double column(const StereoEvaluation& e, int side, const std::string& key) {
  for (const ScoreColumn& c : stereoScoreColumns())
    if (c.key == key) return e.mean(side, c.get);
  ADD_FAILURE() << "no column " << key;
  return NAN;
}

StereoEvaluation runSet(const std::vector<std::string>& frames, ParamSet params) {
  const PipelineInterface& p = pipelineById("stereo");
  std::vector<FrameFiles> files;
  for (const auto& f : frames) files.push_back({f, "", true, {}});
  auto set = p.load(files, nullptr);
  const BatchResult r = runBatch(p, *set, params, 1, p.defaultMatchRadius());
  EXPECT_TRUE(r.total.has_value());
  return r.total ? std::any_cast<const StereoEvaluation&>(*r.total) : StereoEvaluation{};
}

std::vector<std::string> isccFrames(const std::string& dir) {
  std::vector<std::string> out;
  for (int k = 1; k <= 11; ++k) out.push_back(dir + "/i" + std::to_string(k) + "_ref.png");
  return out;
}

// Pandora's occlusion mask: a palette PNG, white = not occluded.
cv::Mat readNonOccluded(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.channels() > 1) cv::extractChannel(m, m, 0);
  return m > 127;
}

}  // namespace

TEST(RealDataStereo, IsccTableIIWithinThreeHundredthsOfThePaper) {
  ORCHARD_REQUIRE_DATA(dir, "iscc2019-trunks");
  const PipelineInterface& p = pipelineById("stereo");
  ParamSet params = p.defaultParams();
  params.setText("matcher", "gf");
  const StereoEvaluation e = runSet(isccFrames(dir), params);
  ASSERT_EQ(e.images.size(), 22u);
  std::cout << p.evaluationMarkdown(Evaluation(e), "ISCC 2019, all 11 pairs, default parameters (gf)");
  // Table II of the paper, groups I_s^(1) and I_s^(2).
  const double paper[2][3] = {{0.7795, 0.9896, 0.9683}, {0.7781, 0.9841, 0.9627}};
  for (int side = 0; side < 2; ++side) {
    EXPECT_NEAR(column(e, side, "tpr"), paper[side][0], 0.03) << "side " << side;
    EXPECT_NEAR(column(e, side, "tnr"), paper[side][1], 0.03) << "side " << side;
    EXPECT_NEAR(column(e, side, "acc"), paper[side][2], 0.03) << "side " << side;
    // Table IV follows from the masks: ALL = ACC^2 (the label-map reading).
    EXPECT_NEAR(column(e, side, "overlap_all"), std::pow(column(e, side, "acc"), 2), 0.01);
    // Table I against the cut-outs: between an empty output (SSIM 0.886) and
    // the truth mask itself (0.984).
    EXPECT_GT(column(e, side, "ssim"), 0.886);
    EXPECT_LT(column(e, side, "ssim"), 0.984);
    // Table III: at the level of the paper (7-10 %; D = 0 everywhere scores 9.95 / 10.15).
    EXPECT_GT(column(e, side, "bad_all"), 5);
    EXPECT_LT(column(e, side, "bad_all"), 11);
  }
}

TEST(RealDataStereo, IsccTableIIIForEveryMatcher) {
  ORCHARD_REQUIRE_DATA(dir, "iscc2019-trunks");
  const PipelineInterface& p = pipelineById("stereo");
  std::cout << "| matcher | bad % -> | bad % <- | trunk bad % -> | trunk bad % <- | median error -> (px) | paper -> | paper <- |\n"
               "|---|---|---|---|---|---|---|---|\n";
  const std::map<std::string, std::pair<double, double>> paper{
      {"fw", {8.26, 8.84}}, {"sw", {7.90, 8.24}}, {"lo", {9.55, 10.0}}, {"bl", {7.31, 7.55}},
      {"bl-nospatial", {7.25, 7.53}}, {"gf", {7.42, 7.71}}, {"sb", {7.61, 8.23}}, {"centroid", {8.25, 8.25}}};
  for (const std::string& id : matcherIds()) {
    ParamSet params = p.defaultParams();
    params.setText("matcher", id);
    const StereoEvaluation e = runSet(isccFrames(dir), params);
    const auto it = paper.find(id);
    std::cout << std::fixed << std::setprecision(2) << "| " << id << " | " << column(e, 0, "bad_all") << " | "
              << column(e, 1, "bad_all") << " | " << column(e, 0, "bad_trunk") << " | " << column(e, 1, "bad_trunk")
              << " | " << column(e, 0, "median_error") << " | "
              << (it == paper.end() ? std::string("-") : std::to_string(it->second.first)) << " | "
              << (it == paper.end() ? std::string("-") : std::to_string(it->second.second)) << " |\n";
    // Every matcher lands in the paper's band: below "no disparity at all"
    // plus a margin, above the centroid-on-truth floor minus a margin.
    EXPECT_LT(column(e, 0, "bad_all"), 12) << id;
    EXPECT_GT(column(e, 0, "bad_all"), 4) << id;
  }
}

TEST(RealDataStereo, MiddleburyConesBestMatcherUnderFivePercentAgainstSgbm) {
  ORCHARD_REQUIRE_DATA(dir, "middlebury2003-stereo");
  const PipelineInterface& p = pipelineById("stereo");
  std::map<std::string, double> cones, teddy;
  for (const std::string& id : matcherIds()) {
    if (id == "centroid") continue;  // one constant per trunk: not a dense matcher
    ParamSet params = p.defaultParams();
    params.setText("matcher", id);
    params.set("full", 1);
    params.set("num_disparities", 64);  // ndisp 64, as the anchors of the spec
    const StereoEvaluation c = runSet({dir + "/cones/cones_image_02.png"}, params);
    const StereoEvaluation t = runSet({dir + "/teddy/teddy_image_02.png"}, params);
    cones[id] = column(c, 0, "bad1_nonocc");
    teddy[id] = column(t, 0, "bad1_all");
  }
  std::cout << "| matcher | cones nonocc bad1 % | teddy all bad1 % |\n|---|---|---|\n";
  std::string best;
  for (const auto& [id, v] : cones) {
    std::cout << "| " << id << " | " << std::fixed << std::setprecision(2) << v << " | " << teddy[id] << " |\n";
    if (best.empty() || v < cones[best]) best = id;
  }
  // The baseline as a user writes it: OpenCV's StereoSGBM 3-way with the
  // P1/P2 of its samples, no padding, no post-filter, invalid pixels holes.
  const cv::Mat l = cv::imread(dir + "/cones/cones_image_02.png"), r = cv::imread(dir + "/cones/cones_image_06.png");
  cv::Mat raw, baseline;
  cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 0, 0, 0, 0, 0, cv::StereoSGBM::MODE_SGBM_3WAY)->compute(l, r, raw);
  raw.convertTo(baseline, CV_32F, 1.0 / 16);
  baseline.setTo(std::numeric_limits<float>::quiet_NaN(), raw < 0);
  const BadPixels sgbm = middleburyBadPixels(baseline, readDisparity(dir + "/cones/cones_disp_02.png", 4), 1,
                                             readNonOccluded(dir + "/cones/pandora_cones_occlusion_left.png"));
  std::cout << "best on cones: " << best << " " << cones[best] << " %; plain OpenCV SGBM 3-way: " << sgbm.percent
            << " %\n";
  EXPECT_LE(cones[best], 5.0) << best;
  EXPECT_NEAR(sgbm.percent, 12.8, 1.0);  // the spec's figure for this baseline
  EXPECT_LT(cones[best], sgbm.percent / 2);
}
