// Apple pipeline speed: the whole pipeline on a 640x480 frame (synthetic, and a
// 640x480 crop of a GRAP Azure Kinect frame) and on a full 1920x1080 GRAP frame,
// against plain-PCL Euclidean clustering (pcl::EuclideanClusterExtraction on a
// kd-tree, the paper's implementation of its costliest step, Table 4: 375 of
// 964 ms) on the same colour-filtered points, measured in the same binary and
// run. Quote results as ratios between these benchmarks.
//   build/tests/bench/orchard_bench_apples --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <filesystem>

#include "bench/bench_ratio.h"
#include "core/apples/apple_scene.h"
#include "apples/apple_clustering.h"
#include "apples/apple_pipeline.h"
#include "rgbd/rgbd_io.h"

using namespace orchard;
using namespace orchard::apples;

namespace {

const std::string kGrapFrame = std::string(ORCHARD_DATA_DIR) +
                               "/grap-azurekinect-apples/20210927_121804_k_r2_e_000_150_138_2_0_C.png";

// A trellis wall at ~1 m seen by a Kinect-like VGA camera (the paper's setup):
// 24 apples (a few touching) in front of leaves, 1 mm depth noise.
std::shared_ptr<const RgbdFrame> syntheticVga() {
  static const auto frame = [] {
    std::vector<orchard::testing::SceneSphere> s;
    Rng rng(11);
    for (int i = 0; i < 24; ++i)
      s.push_back({{rng.uniform(-0.3, 0.3), rng.uniform(-0.22, 0.22), rng.uniform(0.95, 1.1)}, rng.uniform(0.03, 0.04)});
    orchard::testing::SceneOptions o;
    o.depthNoise = 0.001;
    o.backgroundZ = 1.15;
    return std::shared_ptr<const RgbdFrame>(orchard::testing::renderScene(s, o));
  }();
  return frame;
}

std::shared_ptr<const RgbdFrame> grapFrame() {
  static const std::shared_ptr<const RgbdFrame> frame = []() -> std::shared_ptr<const RgbdFrame> {
    if (!std::filesystem::exists(kGrapFrame)) return nullptr;
    const RgbdPaths p = findRgbdCompanions(kGrapFrame);
    return std::make_shared<RgbdFrame>(readRgbdFrame(p.color, p.depth, p.intrinsics));
  }();
  return frame;
}

// The 640x480 window of the GRAP frame around the labelled tree (full resolution).
std::shared_ptr<const RgbdFrame> grapCrop() {
  static const std::shared_ptr<const RgbdFrame> crop = []() -> std::shared_ptr<const RgbdFrame> {
    const auto full = grapFrame();
    if (!full) return nullptr;
    const cv::Rect r(700, 40, 640, 480);
    auto c = std::make_shared<RgbdFrame>(*full);
    c->color = full->color(r).clone();
    c->depth = full->depth(r).clone();
    c->intrinsics.cx -= r.x;
    c->intrinsics.cy -= r.y;
    c->intrinsics.width = r.width;
    c->intrinsics.height = r.height;
    return c;
  }();
  return crop;
}

void runWhole(benchmark::State& state, const std::shared_ptr<const RgbdFrame>& rgbd, bool sphereDiameter = false) {
  if (!rgbd) {
    state.SkipWithError("GRAP data folder missing");
    return;
  }
  AppleFrame frame;
  frame.setRgbd(rgbd);
  ParamSet params = applePipeline().defaultParams();
  if (sphereDiameter) params.setText("diameter_from", "sphere");  // stage 7 skipped: the paper's diameters
  RunReport last;
  for (auto _ : state) {
    frame.cache.inputChanged();
    last = applePipeline().run(params, frame);
  }
  state.counters["apples"] = static_cast<double>(frame.apples.size());
  state.counters["P_r"] = static_cast<double>(frame.colorKept.size());
  for (const auto& s : last.stages) state.counters[s.id + "_ms"] = s.ms;
}

// P_r of a frame, for the clustering comparisons.
struct Filtered {
  AppleFrame frame;
  explicit Filtered(const std::shared_ptr<const RgbdFrame>& rgbd) {
    frame.setRgbd(rgbd);
    applePipeline().run(applePipeline().defaultParams(), frame);
  }
};

void plainPcl(benchmark::State& state, const std::shared_ptr<const RgbdFrame>& rgbd) {
  if (!rgbd) {
    state.SkipWithError("GRAP data folder missing");
    return;
  }
  const Filtered f(rgbd);
  std::size_t clusters = 0;
  for (auto _ : state) {
    // As the paper: copy P_r into a PCL cloud, build the kd-tree, extract.
    pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
    for (auto i : f.frame.colorKept) {
      const auto& p = f.frame.cloud->points[i];
      xyz->push_back({p.x(), p.y(), p.z()});
    }
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(xyz);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(0.003);
    ec.setMinClusterSize(165);
    ec.setMaxClusterSize(10000000);
    ec.setSearchMethod(tree);
    ec.setInputCloud(xyz);
    std::vector<pcl::PointIndices> out;
    ec.extract(out);
    clusters = out.size();
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["P_r"] = static_cast<double>(f.frame.colorKept.size());
}

void ourClustering(benchmark::State& state, const std::shared_ptr<const RgbdFrame>& rgbd) {
  if (!rgbd) {
    state.SkipWithError("GRAP data folder missing");
    return;
  }
  const Filtered f(rgbd);
  std::size_t clusters = 0;
  for (auto _ : state)
    clusters = euclideanClusters(*f.frame.cloud, f.frame.colorKept, ClusteringParams{}, &*f.frame.intrinsics).size();
  state.counters["clusters"] = static_cast<double>(clusters);
}

void BM_AppleWhole_Synthetic640(benchmark::State& s) { runWhole(s, syntheticVga()); }
void BM_AppleWhole_GrapCrop640(benchmark::State& s) { runWhole(s, grapCrop()); }
void BM_AppleWhole_GrapFull(benchmark::State& s) { runWhole(s, grapFrame()); }
void BM_AppleWhole_GrapFull_SphereDiameter(benchmark::State& s) { runWhole(s, grapFrame(), true); }
void BM_PlainPclEuclidean_Synthetic640(benchmark::State& s) { plainPcl(s, syntheticVga()); }
void BM_PlainPclEuclidean_GrapCrop640(benchmark::State& s) { plainPcl(s, grapCrop()); }
void BM_PlainPclEuclidean_GrapFull(benchmark::State& s) { plainPcl(s, grapFrame()); }
void BM_OurClustering_Synthetic640(benchmark::State& s) { ourClustering(s, syntheticVga()); }
void BM_OurClustering_GrapFull(benchmark::State& s) { ourClustering(s, grapFrame()); }

}  // namespace

BENCHMARK(BM_AppleWhole_Synthetic640)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_AppleWhole_GrapCrop640)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_AppleWhole_GrapFull)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_AppleWhole_GrapFull_SphereDiameter)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlainPclEuclidean_Synthetic640)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlainPclEuclidean_GrapCrop640)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlainPclEuclidean_GrapFull)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OurClustering_Synthetic640)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OurClustering_GrapFull)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Plain PCL clustering alone against our whole pipeline and our clustering,
// on the same points (the ratios printed after the table).
namespace {
const bool kRatios =
    orchard::bench::ratio("BM_PlainPclEuclidean_GrapFull", "BM_AppleWhole_GrapFull",
                          "PCL Euclidean clustering alone / our whole pipeline, full GRAP frame") &&
    orchard::bench::ratio("BM_PlainPclEuclidean_GrapFull", "BM_OurClustering_GrapFull",
                          "PCL Euclidean clustering / our clustering, full GRAP frame") &&
    orchard::bench::ratio("BM_PlainPclEuclidean_Synthetic640", "BM_AppleWhole_Synthetic640",
                          "PCL Euclidean clustering alone / our whole pipeline, synthetic 640x480");
}  // namespace
