// `apples run` and `params apples`.
#include <filesystem>
#include <iostream>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "apples/apple_batch.h"
#include "apples/apple_eval.h"
#include "apples/apple_inputs.h"
#include "apples/apple_overlay.h"
#include "apples/apple_dataset.h"
#include "cli_common.h"
#include "eval/metrics_export.h"
#include "framework/errors.h"
#include "framework/provenance.h"

namespace orchard::cli {
namespace {

struct AppleRunOptions {
  std::vector<std::string> frames, depths, intrinsics, truths, metrics;
  std::string out, dumpDir;
  int repeat = 1;
  double matchRadius = 0.04;
  bool noTruth = false;
  ParamOptions params;
};

// One value for every frame, or one per frame in order.
const std::string& perFrame(const std::vector<std::string>& v, std::size_t i, const char* option, std::size_t frames) {
  static const std::string none;
  if (v.empty()) return none;
  if (v.size() == 1 && std::string(option) == "--intrinsics") return v.front();
  if (v.size() != frames)
    throw Error(std::string(option) + " is given " + std::to_string(v.size()) + " times for " + std::to_string(frames) +
                " frames; give one per frame, in order");
  return v[i];
}

void runApples(const AppleRunOptions& o) {
  const ParamSet params = o.params.build(apples::applePipeline().defaultParams(), "apples");
  std::vector<std::string> files;
  std::vector<apples::AppleBatchInput> inputs;
  for (std::size_t i = 0; i < o.frames.size(); ++i) {
    apples::AppleInputFiles f;
    f.frame = o.frames[i];
    f.depth = perFrame(o.depths, i, "--depth", o.frames.size());
    f.intrinsics = perFrame(o.intrinsics, i, "--intrinsics", o.frames.size());
    f.truth = perFrame(o.truths, i, "--gt", o.frames.size());
    f.findTruth = !o.noTruth;
    inputs.push_back(apples::loadAppleInput(f, &files));
  }
  if (!o.dumpDir.empty()) std::filesystem::create_directories(o.dumpDir);
  apples::AppleEvalOptions eval;
  eval.matchRadius = o.matchRadius;
  // Pictures are drawn as each frame finishes, so no frame is kept or re-run.
  auto dump = [&](const apples::AppleBatchInput& in, const apples::AppleFrame& frame) {
    if (o.dumpDir.empty()) return;
    std::optional<apples::AppleEvaluation> e;
    if (in.truth) {
      apples::AppleEvalOptions oe = eval;
      oe.exhaustiveTruth = in.truthExhaustive;
      e = apples::evaluateApples(apples::detectedApples(frame), *in.truth, oe);
    }
    const cv::Mat img = apples::drawAppleOverlay(frame, in.truth ? &*in.truth : nullptr, e ? &*e : nullptr);
    const std::string path = o.dumpDir + "/" + std::filesystem::path(in.name).stem().string() + "_apples.png";
    if (img.empty()) {
      std::cerr << in.name << ": no colour image to draw (unorganized cloud); " << path << " not written\n";
      return;
    }
    if (!cv::imwrite(path, img)) throw IoError(path, "cannot write image");
  };
  const apples::AppleBatchResult result = apples::runAppleBatch(inputs, params, o.repeat, eval, {}, dump);

  for (const auto& f : result.frames) {
    std::cout << f.name << ": " << f.results["apples"].size() << " apples, "
              << f.results["timings_ms"]["total"].get<double>() << " ms (";
    bool first = true;
    for (const auto& s : f.results["stages"]) {
      const std::string id = s["id"].get<std::string>();
      std::cout << (first ? "" : ", ") << id << " " << f.results["timings_ms"][id].get<double>();
      first = false;
    }
    std::cout << ")\n";
  }
  if (result.total) std::cout << "\n" << apples::appleEvaluationMarkdown(*result.total, "Apple detection performance");

  nlohmann::json j = result.toJson();
  j["pipeline"] = "apples";
  j["params"] = params.toJson("apples")["params"];
  j["seed"] = params.integer("seed");
  j["provenance"] = exportProvenance(files, params, "apples");
  if (!o.out.empty()) writeOutput(o.out, j.dump(2) + "\n");
  if (!o.metrics.empty() && !result.total)
    throw Error("--metrics needs ground truth (--gt, a .truth.json or GRAP annotations beside each frame)");
  for (const auto& m : o.metrics)
    writeMetrics(apples::appleMetricsExport(result, "Apple detection performance", j["provenance"]), m);
}

}  // namespace

void printAppleParams(bool asJson) {
  const ParamSet p = apples::applePipeline().defaultParams();
  if (asJson) {
    std::cout << p.toJson("apples").dump(2) << "\n";
    return;
  }
  std::cout << p.table();
  std::cout << "\nStages and the parameters each owns (a change re-runs that stage and those after it):\n";
  for (const auto& s : apples::applePipeline().stages()) {
    std::cout << "  " << s.label << ":";
    for (const auto& spec : s.params) std::cout << " " << spec.key;
    std::cout << "\n";
  }
}

void addAppleCommands(CLI::App& app) {
  auto* cmd = app.add_subcommand("apples", "Apples in coloured RGB-D clouds (Biosystems Engineering, 2016)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<AppleRunOptions>();
  auto* run = cmd->add_subcommand(
      "run",
      "Detect apples. FRAME is a colour image (depth and intrinsics beside it: STEM_C.png -> "
      "STEM_D_depth_u16.png, else STEM_depth.png|tiff; STEM.intrinsics.json, else intrinsics.json in the "
      "folder) or a coloured cloud (an RGB-D frame when STEM_depth.tiff and STEM.xml lie beside it). Ground "
      "truth: --gt, else STEM.truth.json, else GRAP annotations (STEM_annotations.csv) beside the frame.");
  run->add_option("frames", o->frames, "Colour images or coloured clouds")->required();
  run->add_option("--depth", o->depths, "16-bit depth image, one per frame (default: by the naming rule)");
  run->add_option("--intrinsics", o->intrinsics,
                  "Intrinsics .json/.yaml/.xml, one for all frames or one per frame (default: by the naming rule)");
  run->add_option("--gt", o->truths, "Ground-truth sidecar (.truth.json), one per frame");
  run->add_flag("--no-gt", o->noTruth, "Do not look for ground truth beside the frames");
  run->add_option("--out", o->out, "Results JSON (apples, circles, timings_ms per stage, evaluation); - for stdout");
  run->add_option("--metrics", o->metrics, "Write the evaluation (.md, .html, .csv or .json, with provenance); repeatable");
  run->add_option("--repeat", o->repeat, "Run the whole pipeline N times per frame; report median times")
      ->check(CLI::Range(1, 100000));
  run->add_option("--dump-dir", o->dumpDir, "Write each frame's colour image with circles, apples and boxes as PNG");
  run->add_option("--match-radius", o->matchRadius, "Centre distance for matching known-centre truths, m")
      ->check(CLI::Range(0.001, 1.0));
  o->params.add(*run);
  run->callback([o] { runApples(*o); });
}

}  // namespace orchard::cli
