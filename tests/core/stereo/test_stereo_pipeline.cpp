// The stereo pipeline end to end on the synthetic trunk pair: stage caching,
// the interface (load, run, evaluate, truth sidecar with mask PNGs) and
// `orchardlab-cli stereo run` with its outputs and errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotation/frame_truth.h"
#include "cli_run.h"
#include "framework/errors.h"
#include "registry/pipelines.h"
#include "io/disparity_io.h"
#include "stereo/stereo_eval.h"
#include "stereo/stereo_interface.h"
#include "stereo/stereo_pipeline.h"
#include "stereo/stereo_scenes.h"
#include "stereo/stereo_score_columns.h"

namespace fs = std::filesystem;
using namespace orchard;
using namespace orchard::stereo;

namespace {

std::string sceneDir(const std::string& name, double disparity = 24, std::uint64_t seed = 7) {
  const std::string dir = ::testing::TempDir() + "/stereo_" + name;
  fs::remove_all(dir);
  StereoTrunkOptions o;
  o.seed = seed;
  o.disparity = disparity;
  writeStereoScene(renderStereoTrunk(o), dir, "t");
  return dir;
}

double column(const StereoEvaluation& e, int side, const std::string& key) {
  for (const ScoreColumn& c : stereoScoreColumns())
    if (c.key == key) return e.mean(side, c.get);
  return NAN;
}

}  // namespace

TEST(StereoPipeline, SegmentsTheSyntheticTrunkAndRecoversItsDisparity) {
  const std::string dir = sceneDir("e2e", 24);
  const PipelineInterface& p = pipelineById("stereo");
  EXPECT_TRUE(p.acceptsFrame(dir + "/t_ref.png"));
  EXPECT_FALSE(p.acceptsFrame(dir + "/t_tar.png"));
  std::vector<std::string> read;
  auto frames = p.load({{dir + "/t_ref.png", "", true, {}}}, &read);
  EXPECT_EQ(read.size(), 8u);  // 2 images, 2 masks, 2 cut-outs, 2 disparity maps
  ParamSet params = p.defaultParams();
  params.setText("matcher", "gf");
  const nlohmann::json r = frames->run(0, params, 1, {});
  EXPECT_EQ(r["matcher"], "gf");
  ASSERT_TRUE(r["images"][0]["disparity"]["median"].is_number());
  EXPECT_NEAR(r["images"][0]["disparity"]["median"].get<double>(), 24, 1);
  EXPECT_NEAR(r["images"][1]["disparity"]["median"].get<double>(), 24, 1);  // right reference: positive too
  const auto e = frames->evaluate(0, 1);
  ASSERT_TRUE(e.has_value());
  const auto& se = std::any_cast<const StereoEvaluation&>(*e);
  EXPECT_GT(column(se, 0, "tpr"), 0.8);
  EXPECT_GT(column(se, 0, "tnr"), 0.97);
  EXPECT_LT(column(se, 0, "bad_trunk"), 25);
  EXPECT_NEAR(column(se, 0, "overlap_all"), std::pow(column(se, 0, "acc"), 2), 1e-9);
}

TEST(StereoPipeline, AMatcherChangeRerunsOnlyTheDisparityStages) {
  StereoTrunkOptions o;
  const SyntheticStereo s = renderStereoTrunk(o);
  auto in = std::make_shared<StereoInput>();
  in->name = "mem";
  in->left = in->leftRaw = s.left;
  in->right = in->rightRaw = s.right;
  StereoFrame f;
  f.setInput(in);
  ParamSet params = stereoPipeline().defaultParams();
  stereoPipeline().run(params, f);
  params.setText("matcher", "sgbm");
  const RunReport again = stereoPipeline().run(params, f);
  ASSERT_GE(again.firstRecomputed, 0);
  EXPECT_EQ(again.stages[static_cast<std::size_t>(again.firstRecomputed)].id, "disparity");
  params.set("valley_alpha", 0.5);
  EXPECT_EQ(stereoPipeline().run(params, f).stages[1].reused, false);
}

TEST(StereoPipeline, SameInputSameParametersSameOutput) {
  StereoTrunkOptions o;
  o.seed = 3;
  const SyntheticStereo s = renderStereoTrunk(o);
  auto in = std::make_shared<StereoInput>();
  in->left = in->leftRaw = s.left;
  in->right = in->rightRaw = s.right;
  for (const char* id : {"sgbm", "sb", "gf"}) {
    StereoFrame a, b;
    a.setInput(in), b.setInput(in);
    ParamSet params = stereoPipeline().defaultParams();
    params.setText("matcher", id);
    stereoPipeline().run(params, a);
    stereoPipeline().run(params, b);
    const cv::Mat da = a.disparity[0], db = b.disparity[0];
    EXPECT_EQ(cv::countNonZero((da != db) & (da == da)), 0) << id;
    EXPECT_EQ(cv::countNonZero(a.seg[0].mask != b.seg[0].mask), 0) << id;
  }
}

TEST(StereoTruth, MasksAreSavedAsPngsBesideTheSidecarAndLoadBack) {
  const std::string dir = sceneDir("truth");
  FrameTruth t;
  t.frame = "t_ref.png";
  t.stereo.left = cv::Mat::zeros(288, 384, CV_8U);
  t.stereo.left(cv::Rect(100, 0, 30, 200)).setTo(255);
  t.stereo.leftDisparity = 23.5;
  const std::string sidecar = dir + "/t_ref.truth.json";
  saveFrameTruth(t, sidecar);
  EXPECT_TRUE(fs::exists(dir + "/t_ref.left-mask.png"));
  EXPECT_FALSE(fs::exists(dir + "/t_ref.right-mask.png"));
  const FrameTruth back = loadFrameTruth(sidecar);
  EXPECT_TRUE(back == t);
  // The sidecar's mask replaces the one beside the pair in scoring.
  const PipelineInterface& p = pipelineById("stereo");
  auto frames = p.load({{dir + "/t_ref.png", sidecar, true, {}}}, nullptr);
  frames->run(0, p.defaultParams(), 1, {});
  // Keep the evaluation: a reference into the temporary optional dangles (ASan:
  // heap-use-after-free).
  const auto evaluation = frames->evaluate(0, 1);
  ASSERT_TRUE(evaluation.has_value());
  const auto& e = std::any_cast<const StereoEvaluation&>(*evaluation);
  EXPECT_LT(column(e, 0, "tpr"), 0.5);  // the detected trunk is elsewhere
  // A missing mask PNG is an error naming it.
  fs::remove(dir + "/t_ref.left-mask.png");
  try {
    loadFrameTruth(sidecar);
    ADD_FAILURE() << "no error";
  } catch (const IoError& err) {
    EXPECT_NE(std::string(err.what()).find("t_ref.left-mask.png"), std::string::npos) << err.what();
  }
}

#ifdef ORCHARD_CLI
TEST(StereoCli, RunWritesMaskDisparityAndResults) {
  const std::string dir = sceneDir("cli", 30);
  const auto r = orchard::testing::runCli(
      ORCHARD_CLI, "stereo run " + dir + "/t_ref.png " + dir + "/t_tar.png --matcher sgbm --out " + dir +
                       "/r.json --mask-out " + dir + "/m.png --disparity-out " + dir + "/d.pfm");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Table II"), std::string::npos) << r.output;
  const cv::Mat m = cv::imread(dir + "/m.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_8U);
  const cv::Mat truth = cv::imread(dir + "/t_ref_r_b.png", cv::IMREAD_GRAYSCALE);
  EXPECT_GT(cv::countNonZero(m & truth), 0.8 * cv::countNonZero(truth));
  const cv::Mat d = readDisparity(dir + "/d.pfm");
  cv::Mat onTrunk;
  d.copyTo(onTrunk, truth);
  EXPECT_NEAR(cv::mean(d, (truth > 0) & (d == d))[0], 30, 1.5);
  std::ifstream in(dir + "/r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["pipeline"], "stereo");
  EXPECT_EQ(j["params"]["matcher"], "sgbm");
  // 16-bit PNG as KITTI writes it.
  ASSERT_EQ(orchard::testing::runCli(ORCHARD_CLI, "stereo run " + dir + "/t_ref.png --full --disparity-out " + dir + "/d.png").status, 0);
  EXPECT_EQ(cv::imread(dir + "/d.png", cv::IMREAD_UNCHANGED).type(), CV_16U);
}

TEST(StereoCli, BadInputGetsOneClearError) {
  const std::string dir = sceneDir("cli_bad");
  fs::remove(dir + "/t_tar.png");
  auto r = orchard::testing::runCli(ORCHARD_CLI, "stereo run " + dir + "/t_ref.png");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("t_tar.png"), std::string::npos) << r.output;
  r = orchard::testing::runCli(ORCHARD_CLI, "stereo run " + dir + "/t_ref.png --matcher mrpg");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("mrpg"), std::string::npos) << r.output;
  const std::string ok = sceneDir("cli_calib");
  std::ofstream(ok + "/calib.txt") << "cam0=[1 2 3]\n";
  r = orchard::testing::runCli(ORCHARD_CLI, "stereo run " + ok + "/t_ref.png");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("calib.txt"), std::string::npos) << r.output;
  r = orchard::testing::runCli(ORCHARD_CLI, "stereo run " + ok + "/t_ref.png --set vertical_gamma=3");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("vertical_gamma"), std::string::npos) << r.output;
}

TEST(StereoCli, ParamsListsTheMatchersAndEvalPrintsTheTables) {
  auto r = orchard::testing::runCli(ORCHARD_CLI, "params stereo");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* id : {"fw", "sw", "lo", "bl", "bl-nospatial", "gf", "sb", "centroid", "bm", "sgbm", "sgbm-3way",
                         "census-bm", "census-sgbm"})
    EXPECT_NE(r.output.find(id), std::string::npos) << id;
  const std::string dir = ::testing::TempDir() + "/stereo_eval";
  fs::remove_all(dir);
  for (int k = 1; k <= 2; ++k) {
    StereoTrunkOptions o;
    o.seed = 40 + k;
    o.disparity = 10.0 * k + 5;
    writeStereoScene(renderStereoTrunk(o), dir, "p" + std::to_string(k));
  }
  r = orchard::testing::runCli(ORCHARD_CLI, "eval " + dir + " --pipeline stereo");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* table : {"Table I", "Table II", "Table III", "Table IV"})
    EXPECT_NE(r.output.find(table), std::string::npos) << table << "\n" << r.output;
  r = orchard::testing::runCli(ORCHARD_CLI, "sweep " + dir + " --pipeline stereo --param valley_alpha --range 0.3:0.5:0.1");
  EXPECT_EQ(r.status, 0) << r.output;
}
#endif
