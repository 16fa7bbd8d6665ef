// A pipeline made only for this test (tests/core/toy: one stage, one
// parameter) is registered, and then the registry, datasets and every CLI
// command serve it with no change outside its own files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "annotation/dataset.h"
#include "annotation/frame_truth.h"
#include "cli_run.h"
#include "core/toy/toy_pipeline.h"
#include "registry/pipelines.h"

namespace orchard {
namespace {

namespace fs = std::filesystem;

// Two frames: a.toy annotated (3 of its 4 values should be kept), b.toy not.
fs::path toyDataset(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "a.toy") << "0.2 1.5 2.5 3.5\n";
  std::ofstream(dir / "b.toy") << "4 5\n";
  FrameTruth t;
  t.trunks = {{1.5, 0, 0.1, true}, {2.5, 0, 0.1, true}, {3.5, 0, 0.1, true}};
  saveFrameTruth(t, sidecarPathFor((dir / "a.toy").string()));
  return dir;
}

TEST(ToyPipeline, RegisteredItIsFoundByIdAndByItsInputs) {
  toy::registerToyPipeline();
  ASSERT_NE(findPipeline("toy"), nullptr);
  EXPECT_EQ(pipelines().back()->id(), "toy");
  EXPECT_EQ(pipelineForFrames({"x/a.toy", "b.toy"}).id(), "toy");
  EXPECT_TRUE(isFrameFile("toy", "a.toy"));
  EXPECT_FALSE(isFrameFile("toy", "a.pcd"));
  const Dataset d = scanDatasetFolder(toyDataset("toy_scan").string(), "toy");
  ASSERT_EQ(d.frames.size(), 2u);
  EXPECT_THROW(registerPipeline(toy::makeToyPipeline()), Error) << "an id is registered once";

  // The generic batch and sweep run it.
  const PipelineInterface& p = pipelineById("toy");
  std::vector<FrameFiles> files;
  for (const auto& f : d.frames) files.push_back({f.frame, f.truth, true, {}});
  auto frames = p.load(files, nullptr);
  const BatchResult r = runBatch(p, *frames, p.defaultParams(), 1, p.defaultMatchRadius());
  EXPECT_EQ(r.annotated(), 1);
  EXPECT_EQ(metricValue(p.metrics(*r.total), "All", "recall"), 1.0);
  const auto points = sweepParameter(p, *frames, p.defaultParams(), "threshold", SweepRange::parse("0:3:1"), 0.01);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(metricValue(p.metrics(points[3].evaluation), "All", "recall"), 1.0 / 3);
}

#ifdef ORCHARD_TOY_CLI
TEST(ToyPipeline, EveryCliCommandServesIt) {
  using orchard::testing::runCli;
  const fs::path dir = toyDataset("toy_cli");
  const std::string a = (dir / "a.toy").string();

  auto r = runCli(ORCHARD_TOY_CLI, "pipelines");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("toy\tToy threshold"), std::string::npos) << r.output;
  r = runCli(ORCHARD_TOY_CLI, "params toy");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("threshold"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1: Keep large values: threshold"), std::string::npos) << r.output;

  // run: the pipeline inferred from the input, and the alias, give the same.
  const std::string out1 = (dir / "r1.json").string(), out2 = (dir / "r2.json").string();
  r = runCli(ORCHARD_TOY_CLI, "run " + a + " --set threshold=2 --out " + out1);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("a.toy: 2 kept"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("### Toy performance"), std::string::npos) << r.output;
  r = runCli(ORCHARD_TOY_CLI, "toy run " + a + " --set threshold=2 --out " + out2);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j1 = nlohmann::json::parse(std::ifstream(out1)), j2 = nlohmann::json::parse(std::ifstream(out2));
  EXPECT_EQ(j1["pipeline"], "toy");
  EXPECT_EQ(j1["frames"][0]["kept"], j2["frames"][0]["kept"]);
  EXPECT_EQ(j1["frames"][0]["kept"].size(), 2u);
  EXPECT_EQ(j1["params"]["threshold"], 2);

  // eval and sweep over the folder: the pipeline from its frames.
  r = runCli(ORCHARD_TOY_CLI, "eval " + dir.string() + " --metrics " + (dir / "m.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Toy performance (1 of 2 frames annotated)"), std::string::npos) << r.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "m.json"))["provenance"]["pipeline"], "toy");
  r = runCli(ORCHARD_TOY_CLI, "sweep " + dir.string() + " --param threshold --range 0:3:1 --out " + (dir / "s.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("best threshold = 0 (TP 3)"), std::string::npos) << r.output;

  // A bad value names the key; an unknown pipeline lists the known ones.
  r = runCli(ORCHARD_TOY_CLI, "run " + a + " --set threshold=99");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("threshold"), std::string::npos) << r.output;
  r = runCli(ORCHARD_TOY_CLI, "eval " + dir.string() + " --pipeline nosuch");
  EXPECT_NE(r.status, 0);
}
#endif

}  // namespace
}  // namespace orchard
