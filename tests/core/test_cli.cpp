// The CLI binary end to end: synthesize, run, evaluate, and fail clearly.
#include <gtest/gtest.h>

#include "cli_run.h"

#include <algorithm>
#include <array>
#include <sys/wait.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#ifdef ORCHARD_CLI
namespace {

using orchard::testing::CliRun;
CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/cli_" + name; }

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

// One command table: `run --pipeline trunks`, the alias `trunks run` and
// `run` with the pipeline inferred from a cloud give the same detections.
TEST(Cli, RunAndItsAliasGiveTheSameDetections) {
  const std::string cloud = tmp("alias.pcd");
  ASSERT_EQ(cli("synth orchard --preset plum-winter --seed 4 --width 640 --height-px 360 --out " + cloud).status, 0);
  std::vector<nlohmann::json> results;
  for (const std::string args : {"run --pipeline trunks ", "trunks run ", "run "}) {
    const std::string out = tmp("alias_" + std::to_string(results.size()) + ".json");
    const CliRun r = cli(args + cloud + " --out " + out);
    ASSERT_EQ(r.status, 0) << args << r.output;
    results.push_back(readJson(out));
  }
  ASSERT_FALSE(results[0]["frames"][0]["detections"].empty());
  for (const auto& j : results) {
    EXPECT_EQ(j["pipeline"], "trunks");
    EXPECT_EQ(j["frames"][0]["detections"], results[0]["frames"][0]["detections"]);
  }
  const CliRun list = cli("pipelines");
  ASSERT_EQ(list.status, 0) << list.output;
  EXPECT_NE(list.output.find("trunks\tTrunks from shadows"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("apples\tRed and bicoloured apples"), std::string::npos) << list.output;
}

TEST(Cli, SynthRunEvalRoundTrip) {
  const std::string cloud = tmp("scene.pcd"), gt = tmp("scene_gt.json"), out = tmp("results.json"), md = tmp("table.md");
  CliRun r = cli("synth orchard --preset walnut-spring --seed 3 --width 640 --height-px 360 --out " + cloud + " --gt " + gt);
  ASSERT_EQ(r.status, 0) << r.output;
  r = cli("trunks run " + cloud + " --gt " + gt + " --out " + out + " --metrics " + md + " --repeat 3 --seed 5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| Precision |"), std::string::npos) << r.output;
  const auto j = readJson(out);
  ASSERT_EQ(j["frames"].size(), 1u);
  const auto& f = j["frames"][0];
  ASSERT_TRUE(f["detections"].is_array());
  ASSERT_FALSE(f["detections"].empty());
  for (const auto& d : f["detections"]) {
    EXPECT_TRUE(d.contains("x") && d.contains("y") && d.contains("accepted") && d.contains("score"));
  }
  for (const char* stage : {"sampling", "ground", "extract", "polar", "concavity", "selection", "total"})
    EXPECT_TRUE(f["timings_ms"].contains(stage)) << stage;
  EXPECT_EQ(f["repeat"], 3);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(j["params"]["seed"], 5);
  EXPECT_TRUE(j["provenance"].contains("git_commit"));
  EXPECT_EQ(j["provenance"]["inputs"].size(), 2u);
  EXPECT_TRUE(j.contains("evaluation"));
  std::ifstream table(md);
  std::stringstream ss;
  ss << table.rdbuf();
  EXPECT_NE(ss.str().find("Number of tree"), std::string::npos);

  // `eval` on the saved results gives the same table as the run.
  const std::string md2 = tmp("table2.md");
  r = cli("eval --results " + out + " --gt " + gt + " --metrics " + md2);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream table2(md2);
  std::stringstream ss2;
  ss2 << table2.rdbuf();
  // Same tables; the provenance differs (other inputs, other date) but both
  // carry the run's seed.
  const auto tables = [](const std::string& md) { return md.substr(0, md.find("### Provenance")); };
  EXPECT_EQ(tables(ss.str()), tables(ss2.str()));
  EXPECT_NE(ss2.str().find("- Seed: 5"), std::string::npos) << ss2.str();
  EXPECT_NE(ss.str().find("- Seed: 5"), std::string::npos) << ss.str();
}

// A folder is a dataset: frames with sidecars are scored, the others are run
// but not scored; every export carries its provenance.
TEST(Cli, EvalAndSweepTakeADatasetFolder) {
  const std::string dir = tmp("dataset");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (int seed : {2, 3, 4}) {
    const std::string stem = dir + "/frame" + std::to_string(seed);
    const std::string gt = seed == 4 ? tmp("unannotated.json") : stem + ".truth.json";
    ASSERT_EQ(cli("synth orchard --preset plum-winter --seed " + std::to_string(seed) +
                  " --width 640 --height-px 360 --out " + stem + ".pcd --gt " + gt).status, 0);
  }
  const std::string html = tmp("dataset.html"), csv = tmp("dataset.csv"), json = tmp("dataset.json");
  CliRun r = cli("eval " + dir + " --set t_o=250 --metrics " + html + " --metrics " + csv + " --metrics " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 3 frames annotated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| Precision |"), std::string::npos) << r.output;
  const auto j = readJson(json);
  EXPECT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["provenance"]["params"]["t_o"], 250.0);
  EXPECT_EQ(j["provenance"]["inputs"].size(), 5u);  // three clouds, two sidecars
  std::ifstream csvIn(csv);
  std::string first;
  std::getline(csvIn, first);
  EXPECT_EQ(first.rfind("# orchardlab_version: ", 0), 0u) << first;
  std::stringstream page;
  page << std::ifstream(html).rdbuf();
  EXPECT_NE(page.str().find("<table>"), std::string::npos);
  EXPECT_NE(page.str().find("commit "), std::string::npos);
  EXPECT_NE(page.str().find("Provenance"), std::string::npos);

  const std::string curve = tmp("dataset_sweep.csv");
  r = cli("sweep " + dir + " --param t_o --range 100:300:100 --out " + curve);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("best t_o = "), std::string::npos) << r.output;
  std::ifstream in(curve);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) rows += !line.empty() && line[0] != '#';
  EXPECT_EQ(rows, 4);  // header + 3 values

  r = cli("eval " + dir + " --gt " + tmp("unannotated.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--gt cannot be combined"), std::string::npos) << r.output;
}

TEST(Cli, SweepWritesOneCsvRowPerValue) {
  const std::string cloud = tmp("sweep.pcd"), gt = tmp("sweep.truth.json"), csv = tmp("sweep.csv");
  ASSERT_EQ(cli("synth orchard --preset plum-winter --seed 2 --width 640 --height-px 360 --out " + cloud + " --gt " + gt).status, 0);
  const CliRun r = cli("sweep " + cloud + " --gt " + gt + " --param t_o --range 100:400:100 --out " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(csv);
  std::string line;
  int rows = 0, comments = 0;
  while (std::getline(in, line)) (line[0] == '#' ? comments : rows) += 1;
  EXPECT_EQ(rows, 5);  // header + 4 values
  EXPECT_GE(comments, 5);  // provenance: version, commit, date, pipeline, seed, params, inputs
  EXPECT_NE(cli("sweep " + cloud + " --gt " + gt + " --param t_o --range 1:2").status, 0);
}

// --threads N, before or after the command (and its alias): the same
// detections on one thread and on three; a bad count is one error naming it.
TEST(Cli, ThreadsChangeNothingButTheTime) {
  const std::string cloud = tmp("threads.pcd");
  ASSERT_EQ(cli("synth orchard --preset walnut-spring --seed 6 --out " + cloud).status, 0);
  std::vector<nlohmann::json> results;
  for (const std::string args : {"--threads 1 run --pipeline trunks ", "run --pipeline trunks --threads 3 ",
                                 "trunks run --threads 2 "}) {
    const std::string out = tmp("threads_" + std::to_string(results.size()) + ".json");
    const CliRun r = cli(args + cloud + " --out " + out);
    ASSERT_EQ(r.status, 0) << args << r.output;
    results.push_back(readJson(out));
  }
  ASSERT_FALSE(results[0]["frames"][0]["detections"].empty());
  for (const auto& j : results) {
    EXPECT_EQ(j["frames"][0]["detections"], results[0]["frames"][0]["detections"]);
    EXPECT_EQ(j["frames"][0]["ground_plane"], results[0]["frames"][0]["ground_plane"]);
  }
  const CliRun bad = cli("run " + cloud + " --threads -2");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--threads"), std::string::npos) << bad.output;
}

TEST(Cli, ErrorsAreOneLineNamingTheFileOrKey) {
  CliRun r = cli("trunks run /nonexistent/cloud.pcd");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent/cloud.pcd"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  const std::string cloud = tmp("small.xyz");
  std::ofstream(cloud) << "1 0 0\n2 0 0\n3 1 0\n";
  r = cli("trunks run " + cloud + " --set t_p=9");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("t_p"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[0.01, 2]"), std::string::npos) << r.output;

  r = cli("trunks run " + cloud + " --set nosuchkey=1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("nosuchkey"), std::string::npos) << r.output;

  r = cli("trunks run " + cloud + " --gt /nonexistent/gt.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent/gt.json"), std::string::npos) << r.output;
}

TEST(Cli, ParamsTableListsEveryKeyWithRange) {
  const CliRun r = cli("params trunks");
  ASSERT_EQ(r.status, 0);
  for (const char* key : {"sample_size", "t_p", "mu_1", "theta_n", "k_o", "t_o", "seed"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
  EXPECT_NE(r.output.find("[1000, 10000000]"), std::string::npos);
  const CliRun j = cli("params trunks --json");
  ASSERT_EQ(j.status, 0);
  EXPECT_EQ(nlohmann::json::parse(j.output)["params"]["k_o"], 11);
}
#endif
