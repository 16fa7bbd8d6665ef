// Reader speed, each beside the way a user would write it without OrchardLab,
// measured in the same run (quote the ratios):
//  * a 1,000,000-point text cloud: loadCloud against a getline loop that
//    skips comments and reads x y z with an istringstream, into a vector;
//  * a stereo calibration YAML (stereoCalibrate's K1 D1 K2 D2 R T): our
//    parser (framework/calibration_tree) against cv::FileStorage reading the
//    same six matrices;
//  * one synthetic 640x480 apple frame rendered (the apple tests' scenes).
//   build/tests/bench/orchard_bench_io
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "framework/calibration_tree.h"
#include "io/cloud_io.h"
#include "synth/apple_camera.h"
#include "synth/apple_tree.h"

using namespace orchard;

namespace {

std::string scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("orchard_bench_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return (d / name).string();
}

const std::string& millionPointText() {
  static const std::string path = [] {
    PointCloud c;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-20.f, 20.f);
    c.points.resize(1000000);
    for (auto& p : c.points) p = {u(rng), u(rng), u(rng)};
    c.width = static_cast<std::uint32_t>(c.points.size());
    c.height = 1;
    const std::string p = scratch("million.xyz");
    writeTextCloud(c, p);
    return p;
  }();
  return path;
}

void BM_LoadTextCloud1M(benchmark::State& s) {
  const std::string& path = millionPointText();
  for (auto _ : s) benchmark::DoNotOptimize(loadCloud(path).points.size());
}

void BM_IfstreamTextCloud1M(benchmark::State& s) {
  const std::string& path = millionPointText();
  for (auto _ : s) {
    std::ifstream in(path);
    std::vector<float> xyz;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;  // the header comment
      std::istringstream fields(line);
      float x, y, z;
      if (fields >> x >> y >> z) xyz.insert(xyz.end(), {x, y, z});
    }
    if (xyz.size() != 3000000) s.SkipWithError("the baseline did not read every point");
    benchmark::DoNotOptimize(xyz.size());
  }
}

const std::string& stereoYaml() {
  static const std::string path = [] {
    const std::string p = scratch("rig.yaml");
    cv::FileStorage fs(p, cv::FileStorage::WRITE);
    fs << "K1" << cv::Mat(cv::Matx33d(700, 0, 640, 0, 700, 360, 0, 0, 1)) << "D1" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "K2" << cv::Mat(cv::Matx33d(701, 0, 641, 0, 701, 359, 0, 0, 1)) << "D2" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat(cv::Vec3d(-0.12, 0, 0));
    return p;
  }();
  return path;
}

void BM_OurCalibrationYaml(benchmark::State& s) {
  for (auto _ : s) {
    const CalibNode root = readCalibrationFile(stereoYaml(), "calibration");
    for (const char* k : {"K1", "D1", "K2", "D2", "R", "T"}) benchmark::DoNotOptimize(calibMatrix(root, k, "").data);
  }
}

void BM_OpenCvFileStorageYaml(benchmark::State& s) {
  for (auto _ : s) {
    cv::FileStorage fs(stereoYaml(), cv::FileStorage::READ);
    for (const char* k : {"K1", "D1", "K2", "D2", "R", "T"}) {
      cv::Mat m;
      fs[k] >> m;
      benchmark::DoNotOptimize(m.data);
    }
  }
}

void BM_RenderAppleTree640(benchmark::State& s) {
  AppleTreeOptions o;
  o.seed = 7;
  for (auto _ : s) benchmark::DoNotOptimize(renderAppleTree(o).frame.depth.data);
}

}  // namespace

BENCHMARK(BM_LoadTextCloud1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IfstreamTextCloud1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OurCalibrationYaml)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvFileStorageYaml)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderAppleTree640)->Unit(benchmark::kMillisecond);
