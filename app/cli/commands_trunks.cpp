// `trunks run` and `params`.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "eval/trunk_eval.h"
#include "framework/errors.h"
#include "framework/provenance.h"
#include "io/cloud_io.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_overlay.h"
#include "trunks/trunk_dataset.h"

#include <opencv2/imgcodecs.hpp>

namespace orchard::cli {
namespace {

struct TrunkRunOptions {
  std::vector<std::string> clouds;
  std::vector<std::string> truths;
  std::string out;
  std::vector<std::string> metrics;
  int repeat = 1;
  double matchRadius = 0.5;
  std::string dumpDir;
  ParamOptions params;
};

// Pictures of each frame's intermediate results (the pipeline is re-run: the
// batch keeps only the results JSON).
void dumpImages(const std::vector<trunks::TrunkBatchInput>& inputs, const ParamSet& params, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& in : inputs) {
    trunks::TrunkFrame frame;
    frame.setCloud(in.cloud);
    trunks::trunkPipeline().run(params, frame);
    const std::string stem = dir + "/" + std::filesystem::path(in.name).stem().string();
    for (std::size_t i = 0; i < frame.polar.size(); ++i) {
      const int scale = i == 0 ? 8 : 2;
      const std::string path = stem + "_polar" + std::to_string(i + 1) + ".png";
      if (!cv::imwrite(path, trunks::drawPolarLevel(frame, static_cast<int>(i), scale, in.truth ? &*in.truth : nullptr)))
        throw IoError(path, "cannot write image");
    }
    const std::string path = stem + "_density.png";
    if (!cv::imwrite(path, trunks::drawDensityMap(frame, static_cast<int>(params.integer("k_o")), 2)))
      throw IoError(path, "cannot write image");
  }
}

void runTrunks(const TrunkRunOptions& o) {
  const ParamSet params = o.params.build(trunks::trunkPipeline().defaultParams(), "trunks");
  std::vector<std::string> files;
  const std::vector<trunks::TrunkBatchInput> inputs =
      trunks::loadTrunkInputs(datasetFromArgs(o.clouds, o.truths, "trunks"), &files);
  TrunkEvalOptions eval;
  eval.matchRadius = o.matchRadius;
  const trunks::TrunkBatchResult result = trunks::runTrunkBatch(inputs, params, o.repeat, eval);
  if (!o.dumpDir.empty()) dumpImages(inputs, params, o.dumpDir);

  for (const auto& f : result.frames) {
    int trees = 0;
    for (const auto& d : f.results["detections"]) trees += d["accepted"].get<bool>();
    std::cout << f.name << ": " << trees << " trees, " << f.results["detections"].size() << " candidates, "
              << f.results["timings_ms"]["total"].get<double>() << " ms";
    std::cout << " (";
    bool first = true;
    for (const auto& s : f.results["stages"]) {
      std::cout << (first ? "" : ", ") << s["id"].get<std::string>() << " " << f.results["timings_ms"][s["id"].get<std::string>()].get<double>();
      first = false;
    }
    std::cout << ")\n";
  }
  if (result.total) std::cout << "\n" << evaluationMarkdown(*result.total, "Tree detection performance");

  nlohmann::json j = result.toJson();
  j["pipeline"] = "trunks";
  j["params"] = params.toJson("trunks")["params"];
  j["seed"] = params.integer("seed");
  j["provenance"] = exportProvenance(files, params, "trunks");
  if (!o.out.empty()) writeOutput(o.out, j.dump(2) + "\n");
  if (!o.metrics.empty()) {
    if (!result.total) throw Error("--metrics needs ground truth (--gt, or a .truth.json beside each cloud)");
    for (const std::string& path : o.metrics)
      writeMetrics(trunks::trunkMetricsExport(result, "Tree detection performance", j["provenance"]), path);
  }
}

}  // namespace

void addTrunkCommands(CLI::App& app) {
  auto* params = app.add_subcommand("params", "Print a pipeline's parameters (key, default, range, unit)");
  auto pipelineName = std::make_shared<std::string>("trunks");
  auto asJson = std::make_shared<bool>(false);
  params->add_option("pipeline", *pipelineName, "Pipeline")->check(CLI::IsMember({"trunks", "apples"}));
  params->add_flag("--json", *asJson, "Print the defaults as a JSON preset");
  params->callback([pipelineName, asJson] {
    if (*pipelineName == "apples") return printAppleParams(*asJson);
    const ParamSet p = trunks::trunkPipeline().defaultParams();
    if (*asJson) std::cout << p.toJson(*pipelineName).dump(2) << "\n";
    else {
      std::cout << p.table();
      std::cout << "\nStages and the parameters each owns (a change re-runs that stage and those after it):\n";
      for (const auto& s : trunks::trunkPipeline().stages()) {
        std::cout << "  " << s.label << ":";
        for (const auto& spec : s.params) std::cout << " " << spec.key;
        std::cout << "\n";
      }
    }
  });

  auto* trunksCmd = app.add_subcommand("trunks", "Trunk detection from shadows (Durand-Petiteville et al., RA-L 2018)");
  trunksCmd->require_subcommand(1);
  auto opts = std::make_shared<TrunkRunOptions>();
  auto* run = trunksCmd->add_subcommand("run", "Detect trunks in point clouds");
  run->add_option("clouds", opts->clouds, "Point clouds (.pcd .ply .xyz .txt .csv .las)")->required();
  run->add_option("--gt", opts->truths, "Ground-truth JSON, one per cloud (default: CLOUD.truth.json if present)");
  run->add_option("--out", opts->out, "Results JSON (detections, timings_ms per stage, evaluation); - for stdout");
  run->add_option("--metrics", opts->metrics, "Write the evaluation (.md, .html, .csv or .json, with provenance); repeatable");
  run->add_option("--repeat", opts->repeat, "Run the whole pipeline N times per cloud; report median times")
      ->check(CLI::Range(1, 100000));
  run->add_option("--dump-dir", opts->dumpDir, "Write each frame's polar images (with coins) and density map as PNG here");
  run->add_option("--match-radius", opts->matchRadius, "Detection-to-truth matching radius, m")
      ->check(CLI::Range(0.01, 10.0));
  opts->params.add(*run);
  run->callback([opts] { runTrunks(*opts); });

}

}  // namespace orchard::cli
