#pragma once
// Pieces every CLI command shares: parameter options (--preset, --set, --seed)
// and writing outputs.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "annotation/dataset.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"

namespace orchard::cli {

struct ParamOptions {
  std::vector<std::string> presets;
  std::vector<std::string> assignments;
  std::string seed;  // validated by the pipeline's own "seed" parameter
  void add(CLI::App& cmd);
  // Defaults, then presets in order, then --set, then --seed. `lenient`
  // skips presets and keys the pipeline does not have (a demo of several).
  ParamSet build(const ParamSet& defaults, const std::string& pipeline, bool lenient = false) const;
};

// Frames from robot recordings: a bag among the inputs stands for the
// messages --topic selects (io/bag/bag_frames.h), paired with --depth-topic
// or --right-topic by stamp.
struct BagOptions {
  std::string topic, depthTopic, rightTopic;
  std::size_t every = 1;
  double from = -1, to = -1;  // s from the topic's first message; < 0: open
  double tolerance = 0.02;    // s
  void add(CLI::App& cmd);
  // `args` with every bag replaced by its frames; on stderr, how many
  // messages were left unpaired and, for a damaged bag, its one error (the
  // exit code then says some frames failed). Errors name the bag and option.
  std::vector<std::string> expand(const std::vector<std::string>& args) const;
};

// Exit codes: 0 success, 2 an error (one line on stderr names the file or
// key), 3 an internal error, 4 a multi-frame run or eval in which some frames
// failed (each named on stderr and in the results; the others are scored).
constexpr int kExitSomeFramesFailed = 4;
// The code the process exits with when the command returns normally.
void setExitCode(int code);
int exitCode();

// A batch's failed frames, one line each on stderr ("orchardlab-cli: error:
// a.pcd (frame 2 of 3): ..."), and the exit code set when there are any. A
// run of one frame throws its error instead (exit 2, as any error).
void reportFailedFrames(const BatchResult& result, std::size_t requested);

// Writes text to a file atomically, or to stdout for "-".
void writeOutput(const std::string& path, const std::string& text);
// "results.json" -> "json"
std::string extensionOf(const std::string& path);

// The pipeline a command runs: `flag` (--pipeline), else the dataset file's
// own (a dataset JSON, or the one in a folder), else the first that reads the
// folder's files or the frames given.
const PipelineInterface& pipelineForInputs(const std::vector<std::string>& args, const std::string& flag);

// The frames of `args`: one dataset file or folder (see annotation/dataset.h),
// or frame files whose ground truth is --gt in order, else the sidecar beside
// each frame when it exists. An explicit --gt file must exist.
Dataset datasetFromArgs(const std::vector<std::string>& args, const std::vector<std::string>& truths,
                        const std::string& pipeline);

// The frames of a dataset as a pipeline loads them; findTruth = false drops
// their sidecars (--no-gt).
std::vector<FrameFiles> frameFiles(const Dataset& dataset, bool findTruth = true);
// "trunks: point clouds ...; apples: ..."
std::string pipelineInputsHelp();

// The whole command line (main() of orchardlab-cli, and of test binaries that
// register a pipeline of their own first).
int runCommandLine(int argc, char** argv);

void addRunCommands(CLI::App& app);  // run, ID run, params, pipelines
void addDatasetCommands(CLI::App& app);
void addBatchCommands(CLI::App& app);  // batch, merge
void addBagCommands(CLI::App& app);    // bag info
void addToolCommands(CLI::App& app);
void addSynthCommands(CLI::App& app);  // `synth NAME` for every pipeline's scenes

}  // namespace orchard::cli
