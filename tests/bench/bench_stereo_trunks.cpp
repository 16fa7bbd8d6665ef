// The stereo-trunks chain (issue 15) on a rendered 1280x720 ZED pair: the
// whole chain per matcher from scratch, each stage's median time as a
// counter, and a T_O change (the cache re-runs the last stage only). The
// matchers and the trunk stages run on one worker thread, or on
// ORCHARD_BENCH_THREADS=N (bench_main.cpp).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "stereo/stereo_input.h"
#include "stereo_trunks/stereo_trunks_pipeline.h"
#include "synth/stereo_orchard.h"

using namespace orchard;

namespace {

std::shared_ptr<const stereo::StereoInput> zedPair() {
  static const std::shared_ptr<const stereo::StereoInput> pair = [] {
    OrchardSceneOptions o;
    o.seed = 7;
    o.layout = orchardLayout("plum-spring");
    const auto dir = std::filesystem::temp_directory_path() / "orchardlab-bench-stereo-trunks";
    const std::string left = writeStereoOrchard(renderStereoOrchard(o, StereoRig::zed()), dir.string());
    return std::make_shared<const stereo::StereoInput>(stereo::loadStereoInput(left));
  }();
  return pair;
}

void BM_StereoTrunksChain(benchmark::State& state, const char* matcher) {
  stereo_trunks::ChainFrame f;
  f.setInput(zedPair());
  const auto& chain = stereo_trunks::stereoTrunksPipeline();
  ParamSet params = chain.defaultParams();
  params.setText("matcher", matcher);
  std::map<std::string, std::vector<double>> stageMs;
  for (auto _ : state) {
    f.cache.inputChanged();
    const RunReport r = chain.run(params, f);
    for (const StageReport& s : r.stages) stageMs[s.id].push_back(s.ms);
  }
  for (auto& [id, ms] : stageMs) state.counters[id + "_ms"] = medianOf(ms);
  state.SetLabel(std::string(matcher) + ", 1280x720 pair, whole chain");
}
BENCHMARK_CAPTURE(BM_StereoTrunksChain, bm, "bm")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_StereoTrunksChain, sgbm, "sgbm")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_StereoTrunksChain, gf, "gf")->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A T_O change after a run: the cache re-runs stage 8 only.
void BM_StereoTrunksRerunSelection(benchmark::State& state) {
  stereo_trunks::ChainFrame f;
  f.setInput(zedPair());
  const auto& chain = stereo_trunks::stereoTrunksPipeline();
  ParamSet params = chain.defaultParams();
  params.setText("matcher", "bm");
  chain.run(params, f);
  double tO = params.real("t_o");
  for (auto _ : state) {
    tO = tO == 200 ? 205 : 200;
    params.set("t_o", tO);
    benchmark::DoNotOptimize(chain.run(params, f).firstRecomputed);
  }
  state.SetLabel("T_O changed: selection only");
}
BENCHMARK(BM_StereoTrunksRerunSelection)->Unit(benchmark::kMillisecond);

}  // namespace
