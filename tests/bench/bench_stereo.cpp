// Stereo pipeline speed (issue: segmentation <= 5 ms per 384x288 image; FW,
// SW, GF <= 10 ms on an ISCC pair's segment), and the matchers on a full
// Middlebury 450x375 pair beside OpenCV's StereoSGBM as a user would call it.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/memory_policy.h"
#include "framework/worker_threads.h"
#include "stereo/matchers/stereo_matcher.h"
#include "stereo/stereo_scenes.h"
#include "stereo/trunk_segmentation.h"

using namespace orchard::stereo;

namespace {

const std::string kData = ORCHARD_DATA_DIR;

// The ISCC pair i10 (or, without the data, the synthetic pair).
struct Pair {
  cv::Mat left, right, leftMask, rightMask;
};
const Pair& isccPair() {
  static const Pair p = [] {
    Pair out;
    const std::string base = kData + "/iscc2019-trunks/i10_";
    out.left = cv::imread(base + "ref.png", cv::IMREAD_COLOR);
    out.right = cv::imread(base + "tar.png", cv::IMREAD_COLOR);
    if (out.left.empty() || out.right.empty()) {
      const SyntheticStereo s = renderStereoTrunk({});
      out.left = s.left, out.right = s.right;
    }
    const SegmentationParams params;
    out.leftMask = segmentTrunk(out.left, params).mask;
    out.rightMask = segmentTrunk(out.right, params).mask;
    return out;
  }();
  return p;
}

const Pair& middleburyPair() {
  static const Pair p = [] {
    Pair out;
    out.left = cv::imread(kData + "/middlebury2003-stereo/cones/cones_image_02.png", cv::IMREAD_COLOR);
    out.right = cv::imread(kData + "/middlebury2003-stereo/cones/cones_image_06.png", cv::IMREAD_COLOR);
    return out;
  }();
  return p;
}

void BM_Segmentation(benchmark::State& state) {
  const Pair& p = isccPair();
  const SegmentationParams params;
  for (auto _ : state) benchmark::DoNotOptimize(segmentTrunk(p.left, params).mask.data);
  state.SetLabel("one 384x288 image, all 8 stages");
}
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMillisecond);

// `settings`: "key=value" changes to the matcher's defaults.
void matchOnSegment(benchmark::State& state, const std::string& id, const std::vector<std::string>& settings = {}) {
  const Pair& p = isccPair();
  const MatcherInfo& m = matcherById(id);
  orchard::ParamSet params = defaultMatcherParams();
  std::string variant;
  for (const std::string& s : settings) params.setAssignment(s), variant += " " + s;
  cv::Mat l = cv::Mat::zeros(p.left.size(), p.left.type()), r = l.clone();
  p.left.copyTo(l, p.leftMask);
  p.right.copyTo(r, p.rightMask);
  const MatchInput in{l, r, p.leftMask, p.rightMask, 0, 64};
  for (auto _ : state) benchmark::DoNotOptimize(matchLeft(m, in, params).data);
  state.SetLabel(id + variant + " on the segment (" + std::to_string(cv::countNonZero(p.leftMask)) +
                 " px), 64 disparities, " + std::to_string(orchard::workerThreads()) + " threads");
}

void matchFull(benchmark::State& state, const std::string& id) {
  const Pair& p = middleburyPair();
  if (p.left.empty()) {
    state.SkipWithError("Middlebury cones not found in ../shared/data");
    return;
  }
  const MatcherInfo& m = matcherById(id);
  const orchard::ParamSet params = defaultMatcherParams();
  const MatchInput in{p.left, p.right, cv::Mat(), cv::Mat(), 0, 64};
  for (auto _ : state) benchmark::DoNotOptimize(matchLeft(m, in, params).data);
  state.SetLabel(id + " full 450x375, 64 disparities");
}

// The baseline: StereoSGBM as its documentation shows it (block 5, the
// P1 = 8 c b^2, P2 = 32 c b^2 of the OpenCV samples, 3-way), on the whole
// pair, no padding or masking.
void plainSgbm(benchmark::State& state, const Pair& p, const std::string& label) {
  if (p.left.empty()) {
    state.SkipWithError("the pair was not found in ../shared/data");
    return;
  }
  const cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 0, 0, 0, 0, 0, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat d;
  for (auto _ : state) {
    sgbm->compute(p.left, p.right, d);
    benchmark::DoNotOptimize(d.data);
  }
  state.SetLabel(label);
}
void BM_OpenCvSgbmFull(benchmark::State& s) { plainSgbm(s, middleburyPair(), "cv::StereoSGBM 3-way, full 450x375"); }
BENCHMARK(BM_OpenCvSgbmFull)->Unit(benchmark::kMillisecond);
void BM_OpenCvSgbmIsccPair(benchmark::State& s) {
  plainSgbm(s, isccPair(), "cv::StereoSGBM 3-way on the whole 384x288 ISCC pair (a user's baseline)");
}
BENCHMARK(BM_OpenCvSgbmIsccPair)->Unit(benchmark::kMillisecond);

}  // namespace

// The matchers are registered from main(): their descriptions live in
// statics of other files, not ready during this file's static initialisation.
int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();  // as the programs do (bench_main.cpp)
  // ORCHARD_BENCH_THREADS=N: the worker threads of the parallel matchers
  // (framework/worker_threads.h) and OpenCV's own; default: one per core.
  if (const char* n = std::getenv("ORCHARD_BENCH_THREADS")) {
    orchard::setWorkerThreads(std::atoi(n));
    cv::setNumThreads(orchard::workerThreads());
  }
  for (const std::string& id : matcherIds()) {
    benchmark::RegisterBenchmark(("BM_Segment/" + id).c_str(), [id](benchmark::State& s) { matchOnSegment(s, id); })
        ->Unit(benchmark::kMillisecond);
    if (id != "centroid")
      benchmark::RegisterBenchmark(("BM_Full/" + id).c_str(), [id](benchmark::State& s) { matchFull(s, id); })
          ->Unit(benchmark::kMillisecond);
  }
  // GF's parts: without the check, with Hosni et al.'s second volume, with the
  // ximgproc median, with the exact (not subsampled) guided filter.
  const std::vector<std::pair<std::string, std::vector<std::string>>> gfVariants = {
      {"gf-no-lr-check", {"gf_lr_check=false"}}, {"gf-right-guided", {"gf_right_map=right-guided"}},
      {"gf-ximgproc-median", {"gf_median_weights=ximgproc"}}, {"gf-exact-filter", {"gf_subsample=1"}}};
  for (const auto& [name, settings] : gfVariants)
    benchmark::RegisterBenchmark(("BM_Segment/" + name).c_str(),
                                 [settings = settings](benchmark::State& s) { matchOnSegment(s, "gf", settings); })
        ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
