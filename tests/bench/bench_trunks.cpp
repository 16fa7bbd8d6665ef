// Trunk pipeline speed on a 777,600-point synthetic ZED cloud, against stages
// 1-3 written the plain way with PCL, measured in the same binary and run.
// Quote results as ratios between these benchmarks, not as absolute times.
#include <benchmark/benchmark.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/random_sample.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "bench_ratio.h"
#include "bench_scene.h"
#include "framework/worker_threads.h"
#include "trunks/ground_extract.h"
#include "trunks/ground_plane.h"
#include "trunks/sampling.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

namespace {

// threads: the worker threads the stages split over (--threads); the
// binary's default is one (bench_main.cpp).
void runWhole(benchmark::State& state, const std::shared_ptr<const PointCloud>& cloud, int threads = 1) {
  const ScopedWorkerThreads scope(threads);
  const auto& pipeline = trunks::trunkPipeline();
  const ParamSet params = pipeline.defaultParams();
  trunks::TrunkFrame frame;
  frame.setCloud(cloud);
  std::size_t trees = 0;
  for (auto _ : state) {
    frame.cache.inputChanged();
    pipeline.run(params, frame);
    trees = frame.selection.detections.size();
  }
  state.counters["candidates"] = static_cast<double>(trees);
  state.counters["points"] = static_cast<double>(cloud->size());
}
void BM_TrunkPipelineWhole(benchmark::State& state) { runWhole(state, bench::zedCloud()); }
BENCHMARK(BM_TrunkPipelineWhole)->Unit(benchmark::kMillisecond)->MinTime(2.0);
void BM_TrunkPipelineWhole_ZedOrganized(benchmark::State& state) { runWhole(state, bench::zedCloudOrganized()); }
BENCHMARK(BM_TrunkPipelineWhole_ZedOrganized)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Re-run after a change of one parameter owned by the given stage: the cost of
// a slider move (stages upstream come from the cache).
void BM_TrunkRerunFromStage(benchmark::State& state) {
  const auto cloud = bench::zedCloud();
  const auto& pipeline = trunks::trunkPipeline();
  ParamSet params = pipeline.defaultParams();
  bench::ParamToggle toggle(params, bench::kStageKeys[state.range(0)]);
  trunks::TrunkFrame frame;
  frame.setCloud(cloud);
  pipeline.run(params, frame);
  for (auto _ : state) {
    toggle.next(params);
    pipeline.run(params, frame);
  }
  state.SetLabel(toggle.key());
}
BENCHMARK(BM_TrunkRerunFromStage)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// Our stages 1-3 alone, called as plain functions (no framework overhead).
void BM_OurStages1to3(benchmark::State& state) {
  const auto cloud = bench::zedCloud();
  trunks::SamplingParams sp;
  trunks::GroundPlaneParams gp;
  trunks::GroundExtractParams ep;
  for (auto _ : state) {
    const auto sample = trunks::randomSample(*cloud, sp);
    const auto plane = trunks::fitGroundPlane(sample, gp);
    const auto ground = trunks::extractGround(*cloud, sample, trunks::groundFromInput(plane, gp.frame), ep);
    benchmark::DoNotOptimize(ground.polar.range.data());
  }
}
BENCHMARK(BM_OurStages1to3)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Stages 1-3 the plain way, as issue 12 writes them: pcl::RandomSample to
// 350,000 points, pcl::SACSegmentation (RANSAC plane, distance threshold
// 0.25 m, at most 100 iterations) and a loop over the full cloud that keeps
// the points within T_p and rotates them into the ground frame.
// The organized cloud's NaNs are removed first (pcl::removeNaNFromPointCloud),
// as a user must before RandomSample and SACSegmentation; inside the timing.
void plainPcl(benchmark::State& state, const std::shared_ptr<const PointCloud>& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr input(new pcl::PointCloud<pcl::PointXYZ>);
  input->reserve(cloud->size());
  for (const auto& p : cloud->points) input->push_back({p.x(), p.y(), p.z()});
  input->width = cloud->width;
  input->height = cloud->height;
  input->is_dense = false;
  const ParamSet params = trunks::trunkPipeline().defaultParams();
  std::size_t finite = 0;
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::Indices kept;
    pcl::removeNaNFromPointCloud(*input, *xyz, kept);
    finite = xyz->size();

    pcl::PointCloud<pcl::PointXYZ>::Ptr sample(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::RandomSample<pcl::PointXYZ> rs;
    rs.setInputCloud(xyz);
    rs.setSample(static_cast<unsigned>(params.integer("sample_size")));
    rs.setSeed(1);
    rs.filter(*sample);

    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(0.25);  // the baseline: the paper's 0.25 m,
    seg.setMaxIterations(100);       // at most 100 iterations
    seg.setOptimizeCoefficients(true);
    seg.setInputCloud(sample);
    pcl::ModelCoefficients coeff;
    pcl::PointIndices inliers;
    seg.segment(inliers, coeff);

    Eigen::Vector3f n(coeff.values[0], coeff.values[1], coeff.values[2]);
    const float d = coeff.values[3];
    const Eigen::Quaternionf q = Eigen::Quaternionf::FromTwoVectors(n, Eigen::Vector3f::UnitZ());
    Eigen::Affine3f T = Eigen::Affine3f::Identity();
    T.rotate(q);
    pcl::PointCloud<pcl::PointXYZ> ground;
    const float tp = static_cast<float>(params.real("t_p"));
    for (const auto& p : xyz->points)
      if (std::fabs(n.dot(p.getVector3fMap()) + d) < tp) ground.push_back(p);
    pcl::PointCloud<pcl::PointXYZ> rotated;
    pcl::transformPointCloud(ground, rotated, T);
    benchmark::DoNotOptimize(rotated.data());
  }
  state.counters["points"] = static_cast<double>(finite);
}
void BM_PlainPclStages1to3(benchmark::State& state) { plainPcl(state, bench::zedCloud()); }
BENCHMARK(BM_PlainPclStages1to3)->Unit(benchmark::kMillisecond)->MinTime(2.0);
void BM_PlainPclStages1to3_ZedOrganized(benchmark::State& state) { plainPcl(state, bench::zedCloudOrganized()); }
BENCHMARK(BM_PlainPclStages1to3_ZedOrganized)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Two worker threads, registered last: the benchmarks after it in one run
// were slower by up to a third (OpenCV's TBB workers stay awake a while).
void BM_TrunkPipelineWhole_ZedOrganized_2Threads(benchmark::State& state) {
  runWhole(state, bench::zedCloudOrganized(), 2);
}
BENCHMARK(BM_TrunkPipelineWhole_ZedOrganized_2Threads)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// The figure: plain PCL's stages 1-3 over our whole pipeline (>= 15x).
const bool kRatios = bench::ratio("BM_PlainPclStages1to3", "BM_TrunkPipelineWhole",
                                  "plain PCL stages 1-3 / our whole pipeline, 777,600 points") &&
                     bench::ratio("BM_PlainPclStages1to3_ZedOrganized", "BM_TrunkPipelineWhole_ZedOrganized",
                                  "plain PCL stages 1-3 / our whole pipeline, organized 1280x720") &&
                     bench::ratio("BM_PlainPclStages1to3_ZedOrganized", "BM_TrunkPipelineWhole_ZedOrganized_2Threads",
                                  "plain PCL stages 1-3 / our whole pipeline on 2 threads, organized 1280x720") &&
                     bench::ratio("BM_TrunkPipelineWhole_ZedOrganized", "BM_TrunkPipelineWhole_ZedOrganized_2Threads",
                                  "our whole pipeline, 1 thread / 2 threads, organized 1280x720") &&
                     bench::ratio("BM_PlainPclStages1to3", "BM_OurStages1to3", "plain PCL stages 1-3 / our stages 1-3");

}  // namespace
