// Commands over a dataset (a dataset file, a folder, or frames with ground
// truth): `eval` prints and writes the same tables as the GUI's metrics panel,
// `sweep` writes a parameter's curve.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apples/apple_dataset.h"
#include "cli_common.h"
#include "eval/metrics_export.h"
#include "eval/trunk_eval.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "trunks/trunk_dataset.h"
#include "trunks/trunk_sweep.h"

namespace orchard::cli {
namespace {

// The pipeline a command runs: --pipeline, else the dataset file's own
// (a dataset JSON, or the one in a folder), else trunks.
std::string pipelineFor(const std::vector<std::string>& args, const std::string& flag) {
  if (!flag.empty()) return flag;
  if (args.size() == 1) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path file(args[0]);
    if (fs::is_directory(file, ec)) file /= kDatasetFileName;
    if (file.extension() == ".json" && fs::exists(file, ec)) return loadDataset(file.string()).pipeline;
  }
  return "trunks";
}

struct EvalOptions {
  std::string pipeline;
  std::vector<std::string> dataset;  // DATASET, or frames
  std::vector<std::string> truths;
  std::string results;               // score an existing results JSON instead of running
  std::vector<std::string> metrics;
  double matchRadius = 0;  // 0: the pipeline's default (trunks 0.5 m, apples 0.04 m)
  bool perFrame = false;
  ParamOptions params;
};

const char* kTitle = "Tree detection performance";

void printFrames(const MetricsExport& m) {
  for (const auto& [name, e] : m.frames) std::cout << "### " << name << "\n\n" << e.markdown << "\n";
}

void writeAll(const MetricsExport& m, const std::vector<std::string>& paths) {
  for (const std::string& p : paths) writeMetrics(m, p);
}

void report(const MetricsExport& m, const EvalOptions& o, std::size_t frames, const char* title) {
  if (o.perFrame) printFrames(m);
  std::cout << "### " << title << " (" << m.frames.size() << " of " << frames << " frames annotated)\n\n"
            << m.total.markdown;
  writeAll(m, o.metrics);
}

void evalApples(const EvalOptions& o) {
  const Dataset dataset = datasetFromArgs(o.dataset, o.truths, "apples");
  const ParamSet params = o.params.build(apples::applePipeline().defaultParams(), "apples");
  std::vector<std::string> files;
  const auto inputs = apples::loadAppleInputs(dataset, &files);
  apples::AppleEvalOptions eval;
  if (o.matchRadius > 0) eval.matchRadius = o.matchRadius;
  const auto result = apples::runAppleBatch(inputs, params, 1, eval);
  if (!result.total) throw Error(dataset.path + ": no frame has ground truth (annotate some, or give --gt)");
  const char* title = "Apple detection performance";
  report(apples::appleMetricsExport(result, title, exportProvenance(files, params, "apples")), o, inputs.size(), title);
}

// Runs the pipeline on every frame and scores the annotated ones.
void evalDataset(const EvalOptions& o) {
  if (pipelineFor(o.dataset, o.pipeline) == "apples") return evalApples(o);
  const Dataset dataset = datasetFromArgs(o.dataset, o.truths, "trunks");
  const ParamSet params = o.params.build(trunks::trunkPipeline().defaultParams(), "trunks");
  std::vector<std::string> files;
  const auto inputs = trunks::loadTrunkInputs(dataset, &files);
  TrunkEvalOptions eval;
  if (o.matchRadius > 0) eval.matchRadius = o.matchRadius;
  const auto result = trunks::runTrunkBatch(inputs, params, 1, eval);
  if (!result.total)
    throw Error(dataset.path + ": no frame has ground truth (annotate some, or give --gt)");
  report(trunks::trunkMetricsExport(result, kTitle, exportProvenance(files, params, "trunks")), o, inputs.size(), kTitle);
}

// Scores the accepted detections of a results JSON (`trunks run --out`).
void evalResults(const EvalOptions& o) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFile(o.results));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(o.results, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.contains("frames") || !j["frames"].is_array())
    throw IoError(o.results, "not an OrchardLab results file (no \"frames\" array)");
  const auto& frames = j["frames"];
  if (frames.size() != o.truths.size())
    throw Error(o.results + " has " + std::to_string(frames.size()) + " frames but --gt is given " +
                std::to_string(o.truths.size()) + " times");
  TrunkEvalOptions opt;
  if (o.matchRadius > 0) opt.matchRadius = o.matchRadius;
  trunks::TrunkBatchResult scored;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::vector<DetectedTrunk> dets;
    for (const auto& d : frames[i].at("detections"))
      if (d.at("accepted").get<bool>()) dets.push_back({d.at("x").get<double>(), d.at("y").get<double>()});
    trunks::TrunkFrameOutcome f;
    f.name = frames[i].value("file", "frame " + std::to_string(i + 1));
    f.evaluation = evaluateTrunks(dets, loadFrameTruth(o.truths[i]), opt);
    if (scored.total) scored.total->accumulate(*f.evaluation);
    else scored.total = f.evaluation;
    scored.frames.push_back(std::move(f));
  }
  std::vector<std::string> files{o.results};
  files.insert(files.end(), o.truths.begin(), o.truths.end());
  nlohmann::json provenance = exportProvenance(files, o.params.build(trunks::trunkPipeline().defaultParams(), "trunks"), "trunks");
  if (j.contains("params")) provenance["params"] = j["params"];  // the run's, not ours
  if (j.contains("seed")) provenance["seed"] = j["seed"];
  const MetricsExport m = trunks::trunkMetricsExport(scored, kTitle, provenance);
  if (o.perFrame) printFrames(m);
  std::cout << m.total.markdown;
  writeAll(m, o.metrics);
}

struct SweepOptions {
  std::string pipeline;
  std::vector<std::string> dataset, truths;
  std::string key, range, out = "-";
  double matchRadius = 0;  // 0: the pipeline's default
  ParamOptions params;
};

void sweepApples(const SweepOptions& o) {
  const ParamSet params = o.params.build(apples::applePipeline().defaultParams(), "apples");
  std::vector<std::string> files;
  const auto inputs = apples::loadAppleInputs(datasetFromArgs(o.dataset, o.truths, "apples"), &files);
  apples::AppleEvalOptions eval;
  if (o.matchRadius > 0) eval.matchRadius = o.matchRadius;
  const auto points = apples::sweepApples(inputs, params, o.key, SweepRange::parse(o.range), eval);
  writeOutput(o.out, csvProvenanceHeader(exportProvenance(files, params, "apples")) + apples::appleSweepCsv(o.key, points));
  const int best = apples::bestAppleSweepPoint(points);
  if (best >= 0 && o.out != "-")
    std::cout << "best " << o.key << " = " << points[best].value << " (TPR " << points[best].evaluation.all().tpr() << ")\n";
}

void runSweep(const SweepOptions& o) {
  if (pipelineFor(o.dataset, o.pipeline) == "apples") return sweepApples(o);
  const ParamSet params = o.params.build(trunks::trunkPipeline().defaultParams(), "trunks");
  std::vector<std::string> files;
  const auto inputs = trunks::loadTrunkInputs(datasetFromArgs(o.dataset, o.truths, "trunks"), &files);
  TrunkEvalOptions eval;
  if (o.matchRadius > 0) eval.matchRadius = o.matchRadius;
  const auto points = trunks::sweepTrunks(inputs, params, o.key, SweepRange::parse(o.range), eval);
  writeOutput(o.out, csvProvenanceHeader(exportProvenance(files, params, "trunks")) + trunks::sweepCsv(o.key, points));
  const int best = trunks::bestSweepPoint(points);
  if (best >= 0 && o.out != "-")
    std::cout << "best " << o.key << " = " << points[best].value << " (Total F1 "
              << trunks::f1Score(points[best].evaluation.bands.back()) << ")\n";
}

}  // namespace

void addDatasetCommands(CLI::App& app) {
  auto eo = std::make_shared<EvalOptions>();
  auto* eval = app.add_subcommand(
      "eval", "Run the pipeline over a dataset and score it against its ground truth (Table II layout)");
  eval->add_option("dataset", eo->dataset,
                   "Dataset file, folder (frames with .truth.json sidecars), or frames with --gt");
  eval->add_option("--gt", eo->truths, "Ground-truth JSON, one per frame, in order");
  eval->add_option("--results", eo->results, "Instead of running: score this results JSON of `trunks run --out`");
  eval->add_option("--metrics", eo->metrics, "Write the metrics (.md, .html, .csv or .json, with provenance); repeatable");
  eval->add_option("--match-radius", eo->matchRadius, "Matching radius, m (default: trunks 0.5, apples 0.04)")
      ->check(CLI::Range(0.001, 10.0));
  eval->add_option("--pipeline", eo->pipeline, "trunks or apples (default: the dataset file's, else trunks)")
      ->check(CLI::IsMember({"trunks", "apples"}));
  eval->add_flag("--per-frame", eo->perFrame, "Also print each frame's table");
  eo->params.add(*eval);
  eval->callback([eo] {
    if (!eo->results.empty() && !eo->dataset.empty()) throw Error("give a DATASET or --results, not both");
    if (eo->results.empty() && eo->dataset.empty()) throw Error("give a DATASET (or --results with --gt)");
    if (!eo->results.empty()) evalResults(*eo);
    else evalDataset(*eo);
  });

  auto so = std::make_shared<SweepOptions>();
  auto* sweep = app.add_subcommand("sweep", "Sweep one parameter over a range across a dataset; write the curve as CSV");
  sweep->add_option("dataset", so->dataset, "Dataset file, folder, or frames with --gt")->required();
  sweep->add_option("--gt", so->truths, "Ground-truth JSON, one per frame (default: FRAME.truth.json)");
  sweep->add_option("--param", so->key, "Parameter key (see `params trunks` / `params apples`)")->required();
  sweep->add_option("--range", so->range, "A:B:STEP")->required();
  sweep->add_option("--out", so->out, "CSV to write; - for stdout");
  sweep->add_option("--match-radius", so->matchRadius, "Matching radius, m (default: trunks 0.5, apples 0.04)")
      ->check(CLI::Range(0.001, 10.0));
  sweep->add_option("--pipeline", so->pipeline, "trunks or apples (default: the dataset file's, else trunks)")
      ->check(CLI::IsMember({"trunks", "apples"}));
  so->params.add(*sweep);
  sweep->callback([so] { runSweep(*so); });
}

}  // namespace orchard::cli
