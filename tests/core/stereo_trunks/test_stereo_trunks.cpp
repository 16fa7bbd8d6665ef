// The stereo-trunks chain (issue 15, item 2): a rendered pair through a
// matcher, its cloud and the trunk pipeline; one cache across the chain.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../../cli_run.h"
#include "../../test_temp.h"
#include "annotation/frame_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "registry/pipelines.h"
#include "stereo/stereo_input.h"
#include "stereo_trunks/stereo_trunks_pipeline.h"
#include "synth/sensor_presets.h"
#include "synth/stereo_orchard.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

// A half-size ZED pair of the orchard of `seed`, written as the CLI does.
std::string renderedPair(const std::string& suite, std::uint64_t seed) {
  OrchardSceneOptions o;
  o.seed = seed;
  o.camera.width = 640;
  o.camera.height = 360;
  return writeStereoOrchard(renderStereoOrchard(o, StereoRig::zed()), (orchard::testing::scratchDir(suite) / "pair").string());
}

ParamSet withMatcher(const std::string& matcher) {
  ParamSet p = stereo_trunks::stereoTrunksPipeline().defaultParams();
  p.setText("matcher", matcher);
  return p;
}

}  // namespace

// The chain matches with SGBM unless told otherwise; the stereo pipeline,
// whose parameters it shares, keeps GF (its ISCC reading).
TEST(StereoTrunks, MatchesWithSgbmByDefaultWhileTheStereoPipelineKeepsGf) {
  EXPECT_EQ(stereo_trunks::stereoTrunksPipeline().defaultParams().choice("matcher"), "sgbm");
  EXPECT_EQ(pipelineById("stereo").defaultParams().choice("matcher"), "gf");
  // Every other matcher parameter is the stereo pipeline's, default for default.
  const ParamSet chain = stereo_trunks::stereoTrunksPipeline().defaultParams();
  const ParamSet stereo = pipelineById("stereo").defaultParams();
  for (const ParamSpec& spec : stereo.specs())
    if (spec.key != "matcher" && spec.key != "full" && chain.has(spec.key)) {
      EXPECT_EQ(chain.value(spec.key), stereo.value(spec.key)) << spec.key;
    }
}

TEST(StereoTrunks, OneCacheAcrossTheChain) {
  const std::string left = renderedPair("StereoTrunksCache", 11);
  stereo_trunks::ChainFrame f;
  f.setInput(std::make_shared<stereo::StereoInput>(stereo::loadStereoInput(left)));
  const auto& chain = stereo_trunks::stereoTrunksPipeline();
  ParamSet p = withMatcher("sgbm");
  EXPECT_EQ(chain.run(p, f).firstRecomputed, 0);
  EXPECT_EQ(chain.run(p, f).firstRecomputed, -1) << "nothing changed, nothing re-runs";
  ASSERT_FALSE(f.trunk.selection.detections.empty());
  ASSERT_TRUE(f.cloud && f.cloud->countFinite() > 100000);
  // T_O: only the last stage.
  p.set("t_o", p.real("t_o") + 10);
  const RunReport to = chain.run(p, f);
  EXPECT_EQ(to.firstRecomputed, static_cast<int>(chain.stages().size()) - 1);
  EXPECT_EQ(chain.stages()[to.firstRecomputed].id, "selection");
  // A trunk stage's parameter: from that stage on.
  p.set("sample_size", static_cast<double>(p.integer("sample_size") / 2));
  EXPECT_EQ(chain.run(p, f).firstRecomputed, stereo_trunks::kFirstTrunkStage);
  // The matcher: from the disparity on.
  p.setText("matcher", "bm");
  const RunReport bm = chain.run(p, f);
  EXPECT_EQ(bm.firstRecomputed, 0);
  EXPECT_EQ(f.stereo.matcher, "bm");
}

TEST(StereoTrunks, FindsTheNearTrunksFromSgbmDisparity) {
  const PipelineInterface& chain = pipelineById("stereo-trunks");
  int truths = 0, found = 0, detections = 0, falsePositives = 0;
  for (std::uint64_t seed : {11, 12}) {
    const std::string left = renderedPair("StereoTrunksFinds" + std::to_string(seed), seed);
    auto frames = chain.load({{left, sidecarPathFor(left), true, {}}}, nullptr);
    const BatchResult r = runBatch(chain, *frames, withMatcher("sgbm"), 1, chain.defaultMatchRadius());
    ASSERT_TRUE(r.total.has_value());
    for (const Metric& m : chain.metrics(*r.total)) {
      if (m.group != "0-5 m" && m.group != "5-10 m") continue;
      // "Matched / truths" and "TP / detections" carry the counts as text.
      int a = 0, b = 0;
      if (m.key == "truths" && std::sscanf(m.text.c_str(), "%d / %d", &a, &b) == 2) found += a, truths += b;
      if (m.key == "detections" && std::sscanf(m.text.c_str(), "%d / %d", &a, &b) == 2)
        detections += b, falsePositives += b - a;
    }
    const double bad2 = metricValue(chain.metrics(*r.total), "Disparity", "bad2");
    EXPECT_LT(bad2, 0.15) << "SGBM on a rendered pair, holes counted as bad";
  }
  ASSERT_GE(truths, 6);
  EXPECT_GE(found, truths - 1) << found << " of " << truths << " trunks within 10 m";
  EXPECT_EQ(falsePositives, 0) << detections << " detections within 10 m";
}

TEST(StereoTrunks, APairWithoutCalibrationIsRefusedNamingIt) {
  const std::string left = renderedPair("StereoTrunksNoCalib", 13);
  fs::remove(fs::path(left).parent_path() / "calib.yml");
  const PipelineInterface& chain = pipelineById("stereo-trunks");
  auto frames = chain.load({{left, "", false, {}}}, nullptr);
  try {
    frames->run(0, chain.defaultParams(), 1, {});
    FAIL() << "ran without a calibration";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(left), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos) << e.what();
  }
}

#ifdef ORCHARD_CLI
TEST(StereoTrunks, TheCliRunsTheChainAndScoresIt) {
  const auto dir = orchard::testing::scratchDir("StereoTrunksCli");
  const orchard::testing::CliRun synth = orchard::testing::runCli(
      ORCHARD_CLI, "synth orchard --seed 14 --width 320 --height-px 180 --out " + (dir / "s.pcd").string() +
                       " --stereo " + (dir / "pair").string());
  ASSERT_EQ(synth.status, 0) << synth.output;
  const orchard::testing::CliRun run = orchard::testing::runCli(
      ORCHARD_CLI, "stereo-trunks run " + (dir / "pair" / "left.png").string() + " --matcher bm --out " +
                       (dir / "r.json").string() + " --dump-dir " + (dir / "dump").string());
  ASSERT_EQ(run.status, 0) << run.output;
  // --dump-dir: the matcher's disparity, then the trunk pipeline's pictures.
  for (const char* picture : {"left_disparity.png", "left_polar1.png", "left_polar2.png", "left_density.png"})
    EXPECT_GT(fs::file_size(dir / "dump" / picture), 100u) << picture;
  EXPECT_NE(run.output.find("Tree detection performance"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Disparity (bm"), std::string::npos) << run.output;
  const nlohmann::json results = nlohmann::json::parse(orchard::readFile((dir / "r.json").string()));
  EXPECT_NE(results.dump().find("\"matcher\":\"bm\""), std::string::npos);
  // The results JSON scores again to the run's own Table II (its detections
  // and truth; no disparity: a results file holds none).
  const orchard::testing::CliRun again = orchard::testing::runCli(
      ORCHARD_CLI, "eval --pipeline stereo-trunks --results " + (dir / "r.json").string() + " --gt " +
                       (dir / "pair" / "left.truth.json").string());
  ASSERT_EQ(again.status, 0) << again.output;
  const auto table = [](const std::string& out) {
    const std::size_t from = out.find("| Number of tree");
    return out.substr(from, out.find("Position error:", from) - from);
  };
  ASSERT_NE(again.output.find("| Number of tree"), std::string::npos) << again.output;
  EXPECT_EQ(table(again.output), table(run.output));
  EXPECT_NE(again.output.find("no true disparity"), std::string::npos) << again.output;
}
#endif
