// `orchardlab-cli apples run` and `params apples` end to end on a synthetic
// RGB-D frame written with the GRAP file names.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>

#include "cli_run.h"
#include "core/apples/apple_scene.h"

#ifdef ORCHARD_CLI
namespace {

using AppleCliRun = orchard::testing::CliRun;
AppleCliRun appleCli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }

// DIR/scene_C.png, scene_D_depth_u16.png, intrinsics.json, scene_C.truth.json.
std::string writeFrame(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/cli_apples_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  orchard::testing::SceneOptions o;
  o.depthNoise = 0.0007;
  const std::vector<orchard::testing::SceneSphere> s{{{-0.15, -0.05, 1.0}, 0.035}, {{0.05, 0.0, 0.95}, 0.037},
                                                     {{0.15, 0.1, 1.05}, 0.034}};
  const auto f = orchard::testing::renderScene(s, o);
  cv::imwrite(dir + "/scene_C.png", f->color);
  cv::imwrite(dir + "/scene_D_depth_u16.png", f->depth);
  const auto& k = f->intrinsics;
  std::ofstream(dir + "/intrinsics.json") << nlohmann::json{{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                                                            {"width", k.width}, {"height", k.height}, {"depth_unit_m", 0.001}};
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& a : s)
    apples.push_back({{"centre", {a.centre.x(), a.centre.y(), a.centre.z()}}, {"diameter", 2 * a.radius},
                      {"centre_known", true}, {"visibility", "full"}, {"kind", "red"}});
  std::ofstream(dir + "/scene_C.truth.json") << nlohmann::json{{"schema_version", 2}, {"kind", "orchardlab-frame-truth"},
                                                                {"frame", "scene_C.png"}, {"apples", apples}};
  return dir;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(CliApples, RunFindsCompanionsTruthAndWritesResults) {
  const std::string dir = writeFrame("run");
  const std::string out = dir + "/results.json", md = dir + "/m.md", csv = dir + "/m.csv", dump = dir + "/dump";
  const AppleCliRun r = appleCli("apples run " + dir + "/scene_C.png --out " + out + " --metrics " + md + " --metrics " + csv +
                    " --seed 3 --repeat 2 --dump-dir " + dump + " --set d_th=0.004");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 apples"), std::string::npos) << r.output;
  const auto j = readJson(out);
  ASSERT_EQ(j["frames"].size(), 1u);
  const auto& f = j["frames"][0];
  ASSERT_EQ(f["apples"].size(), 3u);
  for (const auto& a : f["apples"])
    for (const char* k : {"x", "y", "z", "diameter", "u", "v"}) EXPECT_TRUE(a[k].is_number()) << k;
  for (const char* s : {"distance", "colour", "clusters", "hough", "ransac", "merge", "diameter", "total"})
    EXPECT_TRUE(f["timings_ms"].contains(s)) << s;
  EXPECT_EQ(f["repeat"], 2);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["params"]["d_th"], 0.004);
  EXPECT_EQ(j["pipeline"], "apples");
  EXPECT_EQ(j["provenance"]["inputs"].size(), 4u);  // colour, depth, intrinsics, sidecar
  EXPECT_DOUBLE_EQ(j["evaluation"]["groups"][3]["tpr"].get<double>(), 1.0);
  std::ifstream table(md);
  const std::string text((std::istreambuf_iterator<char>(table)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| All | 3 | 3 (100.0%) |"), std::string::npos) << text;
  EXPECT_TRUE(std::filesystem::exists(csv));
  const cv::Mat img = cv::imread(dump + "/scene_C_apples.png");
  EXPECT_EQ(img.cols, 640);
}

TEST(CliApples, ExplicitFilesAndParams) {
  const std::string dir = writeFrame("explicit");
  std::filesystem::rename(dir + "/scene_D_depth_u16.png", dir + "/other.png");
  const AppleCliRun r = appleCli("apples run " + dir + "/scene_C.png --depth " + dir + "/other.png --intrinsics " + dir +
                    "/intrinsics.json --no-gt --out -");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("\"evaluation\""), std::string::npos);
  const AppleCliRun p = appleCli("params apples");
  ASSERT_EQ(p.status, 0) << p.output;
  for (const char* key : {"color_c11", "d_th", "min_cluster", "d_max", "ransac_iterations", "merge_margin"})
    EXPECT_NE(p.output.find(key), std::string::npos) << key;
  const AppleCliRun pj = appleCli("params apples --json");
  ASSERT_EQ(pj.status, 0);
  EXPECT_EQ(nlohmann::json::parse(pj.output)["params"]["min_cluster"], 165);
  const AppleCliRun paper = appleCli("apples run " + dir + "/scene_C.png --depth " + dir + "/other.png --preset paper --no-gt");
  EXPECT_EQ(paper.status, 0) << paper.output;
}

TEST(CliApples, ErrorsExitTwoWithOneLineNamingTheFileOrKey) {
  const std::string dir = writeFrame("errors");
  std::filesystem::remove(dir + "/intrinsics.json");
  AppleCliRun r = appleCli("apples run " + dir + "/scene_C.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("scene_C.png: no intrinsics"), std::string::npos) << r.output;
  std::ofstream(dir + "/intrinsics.json") << R"({"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5, "width": 320, "height": 480})";
  r = appleCli("apples run " + dir + "/scene_C.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("intrinsics.json: intrinsics are for a 320x480 image"), std::string::npos) << r.output;
  std::ofstream(dir + "/intrinsics.json") << R"({"fy": 525, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480})";
  r = appleCli("apples run " + dir + "/scene_C.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing key \"fx\""), std::string::npos) << r.output;
  r = appleCli("apples run " + dir + "/nothing.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("nothing.png: frame not found"), std::string::npos) << r.output;
  r = appleCli("apples run " + dir + "/scene_C.png --set no_such_key=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no_such_key"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}
#endif

#ifdef ORCHARD_CLI
// `eval` and `sweep` take apple datasets too: a folder of synthetic trees
// (colour, depth, intrinsics and sidecar per frame, as `synth apples` writes).
TEST(CliApples, EvalAndSweepOverAnAppleFolder) {
  const std::string dir = ::testing::TempDir() + "/cli_apples_dataset";
  std::filesystem::remove_all(dir);
  for (int seed : {1, 2})
    ASSERT_EQ(appleCli("synth apples --seed " + std::to_string(seed) + " --name tree" + std::to_string(seed) +
                       " --out " + dir).status, 0);
  const std::string json = dir + "_metrics.json";
  AppleCliRun r = appleCli("eval " + dir + " --pipeline apples --metrics " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 2 frames annotated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("True positive (TPR)"), std::string::npos) << r.output;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["provenance"]["pipeline"], "apples");
  EXPECT_EQ(j["frames"].size(), 2u);
  EXPECT_GT(j["total"]["groups"].back()["true_positives"].get<int>(), 10) << j["total"].dump();

  const std::string csv = dir + "_sweep.csv";
  r = appleCli("sweep " + dir + " --pipeline apples --param min_cluster --range 100:900:400 --out " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream c(csv);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(c, line))
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);  // header + 3 values
  EXPECT_EQ(rows[0].rfind("min_cluster,tpr,fpr", 0), 0u);
  // A larger minimum cluster can only lose apples.
  const auto tp = [](const std::string& row) {
    std::stringstream ss(row);
    std::string cell;
    for (int i = 0; i < 4; ++i) std::getline(ss, cell, ',');
    return std::stoi(cell);
  };
  EXPECT_GE(tp(rows[1]), tp(rows[3]));
  EXPECT_NE(appleCli("sweep " + dir + " --pipeline apples --param no_such --range 1:2:1").status, 0);
}
#endif
