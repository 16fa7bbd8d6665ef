// Convex-surface pipeline speed (issue: the whole pipeline on a 320x240
// depth image <= 10 ms on one core; the paper: 114 ms on an i5-3230M), on
// 640x480, and PCL's LCCP on the same images in the same run, called as its
// example does (supervoxels, then LCCP; lccp_baseline.cpp).
#include <benchmark/benchmark.h>

#include "convex/convex_pipeline.h"
#include "convex/convex_scenes.h"
#include "convex/fruit_scenes.h"
#include "convex/lccp_baseline.h"

using namespace orchard;
using namespace orchard::convex;

namespace {

// A noisy synthetic fruit scene at the camera's resolution (seed 7 is never
// used in a test).
std::shared_ptr<const ConvexInput> scene(bool vga) {
  FruitSceneOptions o;
  o.seed = 7;
  if (vga) o.camera = DepthCamera::kinectVga();
  return convexInputOf(renderFruitScene(o), vga ? "vga" : "qvga");
}

// The whole pipeline from scratch on every iteration (no stage cache).
void wholePipeline(benchmark::State& state, bool vga, const char* stageCount) {
  const auto in = scene(vga);
  ParamSet p(convexPipeline().paramSpecs());
  std::size_t segments = 0;
  for (auto _ : state) {
    ConvexFrame f;
    f.setInput(in);
    convexPipeline().run(p, f);
    segments = f.growing.segments.size();
    benchmark::DoNotOptimize(f.segmentLabels.data);
  }
  state.counters["segments"] = static_cast<double>(segments);
  state.SetLabel(stageCount);
}

void lccp(benchmark::State& state, bool vga) {
  const auto in = scene(vga);
  DepthImage d = limitRange(in->depth, RangeParams{});
  for (auto _ : state) benchmark::DoNotOptimize(lccpSegment(d, 0.6, LccpParams{}).data);
}

void meshOnly(benchmark::State& state, bool vga) {
  const auto in = scene(vga);
  const DepthImage d = limitRange(in->depth, RangeParams{});
  for (auto _ : state) benchmark::DoNotOptimize(buildMesh(d, MeshParams{}).tri.data());
}

}  // namespace

BENCHMARK_CAPTURE(wholePipeline, qvga_320x240, false, "range, mesh, reject, grow")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholePipeline, vga_640x480, true, "range, mesh, reject, grow")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(meshOnly, qvga_320x240, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lccp, qvga_320x240, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lccp, vga_640x480, true)->Unit(benchmark::kMillisecond);
