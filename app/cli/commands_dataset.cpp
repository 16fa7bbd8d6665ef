// Commands over a dataset (a dataset file, a folder, or frames with ground
// truth): `eval` prints and writes the same tables as the GUI's metrics panel,
// `sweep` writes a parameter's curve. Every pipeline alike, through the registry.
#include <filesystem>
#include <iostream>
#include <memory>

#include "annotation/frame_truth.h"
#include "batch/shard.h"
#include "cli_common.h"
#include "eval/metrics_export.h"
#include "framework/atomic_file.h"
#include "framework/json_fields.h"
#include "framework/errors.h"
#include "registry/pipelines.h"

namespace orchard::cli {
namespace {

struct EvalOptions {
  std::string pipeline;
  std::vector<std::string> dataset;  // DATASET, or frames
  std::vector<std::string> truths;
  std::string results;               // score an existing results JSON instead of running
  std::vector<std::string> metrics;
  double matchRadius = 0;  // 0: the pipeline's default
  bool perFrame = false;
  bool failFast = false;
  ParamOptions params;
  BagOptions bag;
};

void report(const MetricsExport& m, const EvalOptions& o, std::size_t frames) {
  if (o.perFrame)
    for (const auto& [name, e] : m.frames) std::cout << "### " << name << "\n\n" << e.markdown << "\n";
  if (frames > 0)
    std::cout << "### " << m.title << " (" << m.frames.size() << " of " << frames << " frames annotated)\n\n";
  std::cout << m.total.markdown;
  for (const std::string& p : o.metrics) writeMetrics(m, p);
}

// Runs the pipeline on every frame and scores the annotated ones.
void evalDataset(const EvalOptions& o) {
  const std::vector<std::string> inputs = o.bag.expand(o.dataset);
  const PipelineInterface& p = pipelineForInputs(inputs, o.pipeline);
  const Dataset dataset = datasetFromArgs(inputs, o.truths, p.id());
  const ParamSet params = o.params.build(p.defaultParams(), p.id());
  std::vector<std::string> files, unreadable;
  const auto frames = p.load(frameFiles(dataset), &files, o.failFast ? nullptr : &unreadable);
  BatchResult result = runBatch(p, *frames, params, 1, o.matchRadius > 0 ? o.matchRadius : p.defaultMatchRadius(), {},
                                {}, o.failFast ? OnFrameError::Stop : OnFrameError::Record);
  addLoadFailures(result, unreadable);
  const std::size_t requested = frames->size() + unreadable.size();
  reportFailedFrames(result, requested);
  if (!result.total) throw Error(dataset.path + ": no frame has ground truth (annotate some, or give --gt)");
  report(batchMetricsExport(p, result, p.evaluationTitle(), exportProvenance(files, params, p.id())), o, requested);
}

// Scores the accepted detections of a results JSON (`run --out`).
void evalResults(const EvalOptions& o) {
  const nlohmann::json j = parseJsonStrict(readFile(o.results), o.results);
  if (!j.contains("frames") || !j["frames"].is_array())
    throw IoError(o.results, "not an OrchardLab results file (no \"frames\" array)");
  const PipelineInterface& p = !o.pipeline.empty() ? pipelineById(o.pipeline)
                               : j.contains("pipeline") && j["pipeline"].is_string()
                                   ? pipelineById(j["pipeline"].get<std::string>())
                                   : *pipelines().front();
  const auto& frames = j["frames"];
  // Without --gt, each frame's own "truth" (a merged batch records the
  // sidecar it was scored against); frames without one are not scored.
  if (!o.truths.empty() && frames.size() != o.truths.size())
    throw Error(o.results + " has " + std::to_string(frames.size()) + " frames but --gt is given " +
                std::to_string(o.truths.size()) + " times");
  const double radius = o.matchRadius > 0 ? o.matchRadius
                        : j.contains("match_radius") && j["match_radius"].is_number()
                            ? j["match_radius"].get<double>()
                            : p.defaultMatchRadius();
  BatchResult scored;
  std::vector<std::string> files{o.results};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string name = frames[i].value("file", "frame " + std::to_string(i + 1));
    if (frames[i].contains("error")) {
      scored.frames.push_back({name, {}, std::nullopt, frames[i]["error"].get<std::string>()});
      continue;
    }
    const std::string truth = !o.truths.empty() ? o.truths[i] : frames[i].value("truth", "");
    if (truth.empty()) continue;
    files.push_back(truth);
    BatchFrame f{name, {}, p.scoreResults(frames[i], loadFrameTruth(truth), radius), ""};
    if (!scored.total) scored.total.emplace();
    p.accumulate(*scored.total, *f.evaluation);
    scored.frames.push_back(std::move(f));
  }
  if (!scored.total)
    throw Error(o.results + ": no frame has ground truth (give --gt, one per frame, or merge a batch run with sidecars)");
  nlohmann::json provenance = exportProvenance(files, o.params.build(p.defaultParams(), p.id()), p.id());
  if (j.contains("params")) provenance["params"] = j["params"];  // the run's, not ours
  if (j.contains("seed")) provenance["seed"] = j["seed"];
  report(batchMetricsExport(p, scored, p.evaluationTitle(), provenance), o, 0);
  reportFailedFrames(scored, frames.size());
}

struct SweepOptions {
  std::string pipeline;
  std::vector<std::string> dataset, truths;
  std::string key, range, out = "-", shard;
  double matchRadius = 0;  // 0: the pipeline's default
  ParamOptions params;
  BagOptions bag;
};

void runSweep(const SweepOptions& o) {
  const std::vector<std::string> inputs = o.bag.expand(o.dataset);
  const PipelineInterface& p = pipelineForInputs(inputs, o.pipeline);
  const ParamSet params = o.params.build(p.defaultParams(), p.id());
  std::vector<std::string> files;
  const auto frames = p.load(frameFiles(datasetFromArgs(inputs, o.truths, p.id())), &files);
  SweepRange range = SweepRange::parse(o.range);
  std::string shardLine;
  if (!o.shard.empty()) {  // one value in N per task; `merge --sweep` gathers the parts
    const Shard shard = parseShard(o.shard);
    range.first = shard.index, range.every = shard.count;
    shardLine = "# shard: " + shard.text() + "\n";
  }
  const auto points = sweepParameter(p, *frames, params, o.key, range,
                                     o.matchRadius > 0 ? o.matchRadius : p.defaultMatchRadius());
  writeOutput(o.out,
              csvProvenanceHeader(exportProvenance(files, params, p.id())) + shardLine + p.sweepCsv(o.key, points));
  const int best = p.bestSweepPoint(points);
  if (best >= 0 && o.out != "-")
    std::cout << "best " << o.key << " = " << points[best].value << " (" << p.bestSweepText(points[best]) << ")"
              << (shardLine.empty() ? "" : " of this shard's values") << "\n";
}

void addPipelineOption(CLI::App* cmd, std::string& target) {
  std::vector<std::string> ids;
  for (const PipelineInterface* p : pipelines()) ids.push_back(p->id());
  cmd->add_option("--pipeline", target, "Pipeline (" + pipelineIds() + "; default: the dataset file's, else the one that reads the frames)")
      ->check(CLI::IsMember(ids));
}

}  // namespace

void addDatasetCommands(CLI::App& app) {
  auto eo = std::make_shared<EvalOptions>();
  auto* eval = app.add_subcommand(
      "eval", "Run the pipeline over a dataset and score it against its ground truth (the paper's tables)");
  eval->add_option("dataset", eo->dataset,
                   "Dataset file, folder (frames with .truth.json sidecars), or frames with --gt");
  eval->add_option("--gt", eo->truths, "Ground-truth JSON, one per frame, in order");
  eval->add_option("--results", eo->results,
                  "Instead of running: score this results JSON of `run --out` or `merge` (truth: --gt, else each frame's own)");
  eval->add_option("--metrics", eo->metrics, "Write the metrics (.md, .html, .csv or .json, with provenance); repeatable");
  eval->add_option("--match-radius", eo->matchRadius, "Matching radius, m (default: the pipeline's)")
      ->check(CLI::Range(0.001, 10.0));
  addPipelineOption(eval, eo->pipeline);
  eval->add_flag("--per-frame", eo->perFrame, "Also print each frame's table");
  eval->add_flag("--fail-fast", eo->failFast,
                 "Stop at the first frame that fails (default: report it, score the others, exit 4)");
  eo->params.add(*eval);
  eo->bag.add(*eval);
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
  sweep->add_option("--param", so->key, "Parameter key (see `params ID`)")->required();
  sweep->add_option("--range", so->range, "A:B:STEP")->required();
  sweep->add_option("--out", so->out, "CSV to write; - for stdout");
  sweep->add_option("--shard", so->shard,
                    "Only every N-th value of the range from the I-th (I = 0..N-1): one task of a sharded sweep; "
                    "`merge --sweep` gathers the parts");
  sweep->add_option("--match-radius", so->matchRadius, "Matching radius, m (default: the pipeline's)")
      ->check(CLI::Range(0.001, 10.0));
  addPipelineOption(sweep, so->pipeline);
  so->params.add(*sweep);
  so->bag.add(*sweep);
  sweep->callback([so] { runSweep(*so); });
}

}  // namespace orchard::cli
