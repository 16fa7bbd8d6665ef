// `batch`: a dataset run into a folder frame by frame (shardable over GNU
// parallel or a Slurm array, resumable after a kill), and `merge`: the
// shards' folders gathered into one results file that `eval --results`
// scores. Every pipeline alike, through the registry.
#include <iostream>
#include <memory>

#include "batch/stored_batch.h"
#include "batch/sweep_merge.h"
#include "framework/atomic_file.h"
#include "cli_common.h"
#include "framework/errors.h"
#include "progress_meter.h"
#include "registry/pipelines.h"

namespace orchard::cli {
namespace {

struct BatchOptions {
  std::string pipeline;
  std::vector<std::string> dataset, truths;
  std::string out, shard = "0/1", progress = "auto";
  bool resume = false, failFast = false;
  double matchRadius = 0;  // 0: the pipeline's default
  ParamOptions params;
  BagOptions bag;
};

void runBatchCommand(const BatchOptions& o) {
  const std::vector<std::string> inputs = o.bag.expand(o.dataset);
  const PipelineInterface& p = pipelineForInputs(inputs, o.pipeline);
  const ParamSet params = o.params.build(p.defaultParams(), p.id());
  const Shard shard = parseShard(o.shard);
  const ProgressStyle style = progressStyle(o.progress);
  const Dataset dataset = datasetFromArgs(inputs, o.truths, p.id());
  const BatchStore store = BatchStore::create(
      o.out, batchManifest(p, dataset.frames, params, o.matchRadius > 0 ? o.matchRadius : p.defaultMatchRadius()));
  ProgressMeter meter(std::cerr, style, "batch " + shard.text());
  std::vector<std::string> errors;
  const StoredBatchProgress done = runStoredBatch(
      p, store, params, {shard, o.resume, o.failFast},
      [&](const StoredBatchProgress& s) {
        if (!s.error.empty()) errors.push_back(s.error);
        meter.update(s.done, s.total, s.skipped, s.failed);
      });
  meter.finish();
  for (const std::string& e : errors) std::cerr << "orchardlab-cli: error: " << e << "\n";
  std::cout << "shard " << shard.text() << " of " << store.manifest().frames.size() << " frames: " << done.total
            << " frames (" << done.done - done.skipped << " run now, " << done.skipped << " already done, " << done.failed
            << " failed) in " << o.out << "\n";
  if (done.failed > 0) setExitCode(kExitSomeFramesFailed);
}

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool sweep = false;
};

void runMerge(const MergeOptions& o) {
  if (o.sweep) {
    std::vector<std::pair<std::string, std::string>> parts;
    for (const std::string& f : o.dirs) parts.emplace_back(f, readFile(f));
    writeOutput(o.out, mergeSweepCsv(parts));
    return;
  }
  const nlohmann::json merged = mergeBatches(o.dirs);
  writeOutput(o.out, merged.dump(1) + "\n");
  if (o.out != "-")
    std::cout << "merged " << merged["frames"].size() << " frames of " << o.dirs.size() << " folder"
              << (o.dirs.size() == 1 ? "" : "s") << " into " << o.out
              << (merged.contains("failed") ? " (" + merged["failed"].dump() + " failed)" : "") << "\n";
}

}  // namespace

void addBatchCommands(CLI::App& app) {
  auto bo = std::make_shared<BatchOptions>();
  auto* batch = app.add_subcommand(
      "batch", "Run a pipeline over many frames into a folder, one result file per frame as it finishes "
               "(shard with --shard I/N under GNU parallel or Slurm; --resume after a kill; then `merge`)");
  batch->add_option("dataset", bo->dataset, "Dataset file, folder, or frames (with --gt, or sidecars beside them)")
      ->required();
  batch->add_option("--out", bo->out, "Batch folder (created; shards of one batch may share it)")->required();
  batch->add_option("--gt", bo->truths, "Ground-truth JSON, one per frame, in order (default: FRAME.truth.json)");
  batch->add_option("--pipeline", bo->pipeline, "Pipeline (" + pipelineIds() + "; default: the one that reads the inputs)");
  batch->add_option("--shard", bo->shard, "Run every N-th frame from frame I (I = 0..N-1; default 0/1: all)");
  batch->add_flag("--resume", bo->resume, "Skip the frames whose result is already in --out (a failed one runs again)");
  batch->add_flag("--fail-fast", bo->failFast, "Stop at the first frame that fails (default: store its error, go on)");
  batch->add_option("--match-radius", bo->matchRadius, "Matching radius, m (default: the pipeline's)")
      ->check(CLI::Range(0.001, 10.0));
  batch->add_option("--progress", bo->progress, "auto (a bar on a terminal, lines in a log), bar, lines or none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  bo->params.add(*batch);
  bo->bag.add(*batch);
  batch->callback([bo] { runBatchCommand(*bo); });

  auto mo = std::make_shared<MergeOptions>();
  auto* merge = app.add_subcommand(
      "merge", "Gather the batch folders of one batch (its shards) into one results JSON for `eval --results`, "
               "or (--sweep) the parts of a sharded sweep into one CSV");
  merge->add_option("inputs", mo->dirs, "Batch folders (`batch --out`), or with --sweep the CSV parts")->required();
  merge->add_flag("--sweep", mo->sweep, "Gather the CSV parts of a sharded sweep (`sweep --shard I/N`) instead");
  merge->add_option("--out", mo->out, "Results JSON to write; - for stdout")->required();
  merge->callback([mo] { runMerge(*mo); });
}

}  // namespace orchard::cli
