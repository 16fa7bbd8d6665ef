// `run --pipeline ID`, its aliases `ID run`, `params ID` and `pipelines`:
// one command table over the registry, so a new pipeline needs no edit here.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "framework/errors.h"
#include "registry/pipelines.h"

namespace orchard::cli {
namespace {

struct RunOptions {
  std::string pipeline;  // empty: inferred from the inputs
  std::vector<std::string> frames, truths, metrics;
  std::map<std::string, std::vector<std::string>> companions;  // --depth, --intrinsics ...
  std::map<std::string, std::vector<std::string>> outputs;     // --mask-out ... (one per frame)
  std::map<std::string, std::string> paramValues;              // --matcher gf: a parameter by its own option
  std::map<std::string, bool> paramFlags;                      // --full: a boolean parameter
  std::string out, dumpDir;
  int repeat = 1;
  double matchRadius = 0;  // 0: the pipeline's default
  bool noTruth = false;
  bool failFast = false;
  ParamOptions params;
  BagOptions bag;
};

// One value for every frame, or one per frame in order.
std::string perFrame(const std::vector<std::string>& v, std::size_t i, const CompanionFile& c, std::size_t frames) {
  if (v.empty()) return "";
  if (v.size() == 1 && c.oneForAll) return v.front();
  if (v.size() != frames)
    throw Error("--" + c.key + " is given " + std::to_string(v.size()) + " times for " + std::to_string(frames) +
                " frames; give one per frame, in order");
  return v[i];
}

// A parameter's option name: "max_disparity" -> "max-disparity".
std::string optionName(std::string key) {
  std::replace(key.begin(), key.end(), '_', '-');
  return key;
}

// --KEY given for a pipeline that does not offer it is an error, not ignored.
void requireOffered(const std::vector<std::string>& offered, const std::string& key, const PipelineInterface& p) {
  if (std::find(offered.begin(), offered.end(), key) == offered.end())
    throw Error("the " + p.id() + " pipeline takes no --" + optionName(key) + " option");
}

void runPipeline(const RunOptions& o) {
  const std::vector<std::string> inputs = o.bag.expand(o.frames);
  const PipelineInterface& p = pipelineForInputs(inputs, o.pipeline);
  ParamOptions withOptions = o.params;
  const std::vector<std::string> offered = p.optionParams();
  for (const auto& [key, value] : o.paramValues)
    if (!value.empty()) requireOffered(offered, key, p), withOptions.assignments.push_back(key + "=" + value);
  for (const auto& [key, on] : o.paramFlags)
    if (on) requireOffered(offered, key, p), withOptions.assignments.push_back(key + "=true");
  const ParamSet params = withOptions.build(p.defaultParams(), p.id());
  std::vector<FrameFiles> files = frameFiles(datasetFromArgs(inputs, o.truths, p.id()), !o.noTruth);
  for (const auto& [key, values] : o.companions) {
    if (values.empty()) continue;
    const auto list = p.companions();
    const auto c = std::find_if(list.begin(), list.end(), [&key = key](const CompanionFile& f) { return f.key == key; });
    if (c == list.end()) throw Error("the " + p.id() + " pipeline takes no --" + key + " file");
    for (std::size_t i = 0; i < files.size(); ++i) files[i].companions[key] = perFrame(values, i, *c, files.size());
  }
  // Per-frame outputs are matched to frames by position, so with them a frame
  // that cannot be read stops the run rather than shift the others' files.
  bool perFrameOutputs = false;
  for (const auto& [key, paths] : o.outputs) perFrameOutputs |= !paths.empty();
  std::vector<std::string> read, unreadable;
  const auto frames = p.load(files, &read, o.failFast || perFrameOutputs ? nullptr : &unreadable);
  const double radius = o.matchRadius > 0 ? o.matchRadius : p.defaultMatchRadius();
  std::vector<std::string> outputKeys;
  for (const OutputFile& out : p.outputs()) outputKeys.push_back(out.key);
  for (const auto& [key, paths] : o.outputs) {
    if (paths.empty()) continue;
    requireOffered(outputKeys, key, p);
    if (paths.size() != frames->size())
      throw Error("--" + key + " is given " + std::to_string(paths.size()) + " times for " +
                  std::to_string(frames->size()) + " frames; give one per frame, in order");
  }
  BatchResult result = runBatch(
      p, *frames, params, o.repeat, radius, {},
      [&](std::size_t i) {
        if (!o.dumpDir.empty()) frames->dumpImages(i, o.dumpDir);
        for (const auto& [key, paths] : o.outputs)
          if (!paths.empty()) frames->writeOutput(i, key, paths[i]);
      },
      o.failFast ? OnFrameError::Stop : OnFrameError::Record);
  addLoadFailures(result, unreadable);
  const std::size_t requested = frames->size() + unreadable.size();
  if (requested == 1) reportFailedFrames(result, requested);  // throws its error

  for (const auto& f : result.frames) {
    if (!f.error.empty()) {
      std::cout << f.name << ": FAILED (" << f.error << ")\n";
      continue;
    }
    std::cout << f.name << ": " << p.resultSummary(f.results) << ", " << f.results["timings_ms"]["total"].get<double>()
              << " ms (";
    bool first = true;
    for (const auto& s : f.results["stages"]) {
      const std::string id = s["id"].get<std::string>();
      std::cout << (first ? "" : ", ") << id << " " << f.results["timings_ms"][id].get<double>();
      first = false;
    }
    std::cout << ")\n";
  }
  if (result.total) std::cout << "\n" << p.evaluationMarkdown(*result.total, p.evaluationTitle());

  nlohmann::json j = batchJson(p, result);
  j["pipeline"] = p.id();
  j["params"] = params.toJson(p.id())["params"];
  if (params.has("seed")) j["seed"] = params.integer("seed");
  j["provenance"] = exportProvenance(read, params, p.id());
  if (!o.out.empty()) writeOutput(o.out, j.dump(2) + "\n");
  if (!o.metrics.empty() && !result.total)
    throw Error("--metrics needs ground truth (--gt, or a .truth.json beside each frame)");
  for (const auto& m : o.metrics) writeMetrics(batchMetricsExport(p, result, p.evaluationTitle(), j["provenance"]), m);
  reportFailedFrames(result, requested);
}

// The options of a run; `fixed` is the pipeline of an alias (`trunks run`).
void addRunOptions(CLI::App* run, const std::shared_ptr<RunOptions>& o, const PipelineInterface* fixed) {
  run->add_option("frames", o->frames, fixed ? fixed->inputs() : "Frames: " + pipelineInputsHelp())->required();
  if (!fixed)
    run->add_option("--pipeline", o->pipeline, "Pipeline (" + pipelineIds() + "); default: the one that reads the inputs");
  run->add_option("--gt", o->truths, "Ground-truth sidecar (.truth.json), one per frame (default: FRAME.truth.json)");
  run->add_flag("--no-gt", o->noTruth, "Do not look for ground truth beside the frames");
  run->add_flag("--fail-fast", o->failFast,
                "Stop at the first frame that fails (default: record it in the results, run the others, exit 4)");
  // Companion files of every pipeline (or of the alias's); a run checks that
  // its pipeline takes the ones given.
  for (const PipelineInterface* p : pipelines()) {
    if (fixed && p != fixed) continue;
    for (const CompanionFile& c : p->companions())
      if (!run->get_option_no_throw("--" + c.key)) run->add_option("--" + c.key, o->companions[c.key], c.help);
  }
  // Outputs and parameter options of every pipeline (or of the alias's).
  for (const PipelineInterface* p : pipelines()) {
    if (fixed && p != fixed) continue;
    for (const OutputFile& f : p->outputs())
      if (!run->get_option_no_throw("--" + f.key)) run->add_option("--" + f.key, o->outputs[f.key], f.help);
    const ParamSet defaults = p->defaultParams();
    for (const std::string& key : p->optionParams()) {
      const std::string name = "--" + optionName(key);
      if (run->get_option_no_throw(name)) continue;
      const ParamSpec& spec = defaults.spec(key);
      std::string help = spec.label + ": " + spec.help;
      if (spec.type == ParamType::Bool) {
        run->add_flag(name, o->paramFlags[key], help + " (same as --set " + key + "=true)");
        continue;
      }
      auto* opt = run->add_option(name, o->paramValues[key], help + " (same as --set " + key + "=VALUE)");
      if (spec.type == ParamType::Choice) opt->check(CLI::IsMember(spec.choices));
    }
  }
  run->add_option("--out", o->out, "Results JSON (detections, timings_ms per stage, evaluation); - for stdout");
  run->add_option("--metrics", o->metrics, "Write the evaluation (.md, .html, .csv or .json, with provenance); repeatable");
  run->add_option("--repeat", o->repeat, "Run the whole pipeline N times per frame; report median times")
      ->check(CLI::Range(1, 100000));
  run->add_option("--dump-dir", o->dumpDir, "Write pictures of each frame's intermediate results as PNG here");
  run->add_option("--match-radius", o->matchRadius, "Detection-to-truth matching radius, m (default: the pipeline's)")
      ->check(CLI::Range(0.001, 10.0));
  o->params.add(*run);
  o->bag.add(*run);
  run->callback([o] { runPipeline(*o); });
}

void printParams(const PipelineInterface& p, bool asJson) {
  const ParamSet params = p.defaultParams();
  if (asJson) {
    std::cout << params.toJson(p.id()).dump(2) << "\n";
    return;
  }
  std::cout << params.table();
  std::cout << "\nStages and the parameters each owns (a change re-runs that stage and those after it):\n";
  for (const StageInfo& s : p.stages()) {
    std::cout << "  " << s.label << ":";
    for (const auto& key : s.keys) std::cout << " " << key;
    std::cout << "\n";
  }
}

}  // namespace

std::vector<FrameFiles> frameFiles(const Dataset& dataset, bool findTruth) {
  std::vector<FrameFiles> out;
  for (const DatasetFrame& f : dataset.frames) out.push_back({f.frame, findTruth ? f.truth : "", findTruth, {}});
  return out;
}

std::string pipelineInputsHelp() {
  std::string out;
  for (const PipelineInterface* p : pipelines()) out += (out.empty() ? "" : "; ") + p->id() + ": " + p->inputs();
  return out;
}

void addRunCommands(CLI::App& app) {
  auto* run = app.add_subcommand("run", "Run a pipeline on frames (and score them where ground truth is known)");
  addRunOptions(run, std::make_shared<RunOptions>(), nullptr);

  // `ID run ...`: the same command with the pipeline fixed.
  for (const PipelineInterface* p : pipelines()) {
    auto* cmd = app.add_subcommand(p->id(), p->title() + " (" + p->paper() + ")");
    cmd->require_subcommand(1);
    auto o = std::make_shared<RunOptions>();
    o->pipeline = p->id();
    addRunOptions(cmd->add_subcommand("run", "Run the " + p->id() + " pipeline; same as `run --pipeline " + p->id() + "`"),
                  o, p);
  }

  auto* params = app.add_subcommand("params", "Print a pipeline's parameters (key, default, range, unit)");
  auto id = std::make_shared<std::string>(pipelines().front()->id());
  auto asJson = std::make_shared<bool>(false);
  std::vector<std::string> ids;
  for (const PipelineInterface* p : pipelines()) ids.push_back(p->id());
  params->add_option("pipeline", *id, "Pipeline (" + pipelineIds() + ")")->check(CLI::IsMember(ids));
  params->add_flag("--json", *asJson, "Print the defaults as a JSON preset");
  params->callback([id, asJson] { printParams(pipelineById(*id), *asJson); });

  auto* list = app.add_subcommand("pipelines", "List the pipelines: id, title, inputs, paper");
  list->callback([] {
    for (const PipelineInterface* p : pipelines())
      std::cout << p->id() << "\t" << p->title() << "\n  inputs: " << p->inputs() << "\n  paper:  " << p->paper() << "\n";
  });
}

}  // namespace orchard::cli
