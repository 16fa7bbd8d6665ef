// From a parameter change to a new polar image and detections ready for the
// GUI to draw: the re-run of the stages after the changed one plus the
// immutable snapshot the runner hands to the views (deep copies of the polar
// images, coins and detections), on the 777,600-point synthetic ZED cloud.
// The GUI's targets: <= 50 ms for a change in stages 4-6, <= 150 ms in stage 1.
#include <benchmark/benchmark.h>

#include "bench_scene.h"
#include "trunks/pipeline_runner.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

namespace {

void BM_ChangeToSnapshot(benchmark::State& state) {
  const auto cloud = bench::zedCloud();
  const auto& pipeline = trunks::trunkPipeline();
  ParamSet params = pipeline.defaultParams();
  bench::ParamToggle toggle(params, bench::kStageKeys[state.range(0)]);
  const std::string& key = toggle.key();
  trunks::TrunkFrame frame;
  frame.setCloud(cloud);
  pipeline.run(params, frame);
  std::uint64_t generation = 0;
  for (auto _ : state) {
    toggle.next(params);
    pipeline.run(params, frame);
    auto snapshot = gui::TrunkFrameSnapshot::of(frame, params, ++generation);
    benchmark::DoNotOptimize(snapshot.get());
  }
  state.SetLabel(key + " (stage " + std::to_string(pipeline.stageOf(key) + 1) + ")");
}
BENCHMARK(BM_ChangeToSnapshot)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

}  // namespace
