#pragma once
// What every pipeline offers the generic code (CLI commands, dataset scoring,
// sweeps, exports, sessions, the GUI's panels), so that none of it names a
// pipeline. Each pipeline implements it once, in its own folder, and is
// listed once, in registry/pipelines.cpp.
//
// The design in a few lines:
//  * Type erasure at the boundary. A pipeline's frames live behind FrameSet
//    (each frame with its typed stage cache), its evaluations behind
//    Evaluation (a std::any holding the pipeline's own type, e.g.
//    TrunkEvaluation). Generic code passes these back to the pipeline that
//    made them and never looks inside; the pipeline renders them as tables
//    (EvaluationText) and as named figures (MetricList) for panels and sweeps.
//  * Templates inside. The stages stay Pipeline<Frame> over a typed Frame, so
//    the hot paths have no virtual call or erased value per point.
//  * The loops are written once, here: a batch (runBatch), a sweep
//    (sweepParameter) and a dataset's metrics export go through FrameSet.
#include <any>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/metrics_export.h"
#include "framework/cancel.h"
#include "framework/errors.h"
#include "framework/params.h"
#include "framework/pipeline.h"
#include "framework/sweep_range.h"

namespace orchard {

struct FrameTruth;
struct RgbdFrame;
class JsonFields;

// One frame as the user names it: the frame file, its ground truth (a sidecar
// or --gt; it may not exist yet) and companion files by the pipeline's keys
// (e.g. "depth", "intrinsics"; empty: by the pipeline's naming rule).
struct FrameFiles {
  std::string frame;
  std::string truth;
  bool findTruth = true;  // also look beside the frame for truth the pipeline knows
  std::map<std::string, std::string> companions;
};

// A companion file a frame may need besides itself; the CLI offers --KEY.
struct CompanionFile {
  std::string key;
  std::string help;
  bool oneForAll = false;  // a single value may serve every frame (a camera's intrinsics)
};

// A file a run can write per frame besides the results JSON (the stereo
// pipeline's --mask-out, --disparity-out); the CLI offers --KEY.
struct OutputFile {
  std::string key;
  std::string help;
};

// A pipeline's evaluation of one frame or of several accumulated: opaque.
using Evaluation = std::any;

// One figure of an evaluation, for panels (value against the previous
// parameter set, better or worse) and sweep charts.
struct Metric {
  std::string group;  // "0-5 m", "Total", "All", "Fully visible"
  std::string key;    // "precision", "recall", "tpr"
  std::string label;  // "Precision"
  double value = 0;   // NaN: undefined
  enum class Better { Higher, Lower, Neither } better = Better::Higher;  // Neither: a count
  bool percent = false;  // a fraction shown as a percentage
  std::string text;      // how to show it ("12 / 14", "0.046 ± 0.021 m"); empty: from value
};
using MetricList = std::vector<Metric>;
// The value of (group, key); NaN when absent.
double metricValue(const MetricList& metrics, const std::string& group, const std::string& key);

// A dataset's frames loaded for one pipeline. Each frame keeps its stage cache
// between runs, so a sweep or a live re-score re-runs only the stages a
// change touches; release() drops it when a batch is done with a frame.
class FrameSet {
 public:
  virtual ~FrameSet() = default;
  virtual std::size_t size() const = 0;
  virtual std::string name(std::size_t i) const = 0;  // the file, for reports
  virtual bool hasTruth(std::size_t i) const = 0;
  // The GUI's edited annotations replace what was loaded.
  virtual void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) = 0;
  // Runs frame i (repeat >= 1 whole runs from scratch, stage times the
  // medians) and returns its results JSON (the pipeline's "results" layout
  // plus "stages", "timings_ms", "repeat"). Errors and Cancelled propagate.
  virtual nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) = 0;
  // Scores frame i's last run against its truth; empty without truth or run.
  virtual std::optional<Evaluation> evaluate(std::size_t i, double matchRadius) const = 0;
  // Pictures of frame i's last run (intermediate results) into `dir`.
  virtual void dumpImages(std::size_t i, const std::string& dir) const = 0;
  // Writes the output `key` (PipelineInterface::outputs) of frame i's last
  // run to `path`; IoError naming it. Default: the pipeline has none.
  virtual void writeOutput(std::size_t i, const std::string& key, const std::string& path) const;
  virtual void release(std::size_t i) = 0;
  // The same frames and truths without the caches (for another thread).
  virtual std::unique_ptr<FrameSet> clone() const = 0;
};

// "a.pcd (frame 2 of 3): ground plane: ..." -- an error of one frame of a
// run, named by its file (and its place when there are several). A message
// that already starts with the file is not given it twice.
std::string frameError(const std::string& file, std::size_t index, std::size_t count, const std::string& what);
// The file a frameError() message names ("" when `message` is not one).
std::string frameErrorFile(const std::string& message);

// A pipeline's load() loop: each frame by `loadOne(const FrameFiles&)`. With
// `skipped`, a frame whose load throws orchard::Error is left out and its
// frameError() message kept there; without, the error propagates, naming
// the frame.
template <class LoadOne>
auto loadEachFrame(const std::vector<FrameFiles>& frames, std::vector<std::string>* skipped, LoadOne loadOne) {
  std::vector<decltype(loadOne(frames.front()))> out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    try {
      out.push_back(loadOne(frames[i]));
    } catch (const Error& e) {
      const std::string message = frameError(frames[i].frame, i, frames.size(), e.what());
      if (!skipped) {
        if (message == e.what()) throw;  // keeps the type (IoError)
        throw Error(message);
      }
      skipped->push_back(message);
    }
  }
  return out;
}

// A named option of a pipeline's demo.
struct DemoRequest {
  ParamSet params;               // the pipeline's, with the user's presets and --set
  std::uint64_t sceneSeed = 1;   // seed of the synthetic scenes
  std::vector<std::string> scenes;  // scene names to show (empty: the pipeline's choice)
  std::string outDir;            // also write the scenes here when not empty
};

// Where a synthetic scene goes: --out, --gt (empty: the scene's own rule, or
// none), --name (the frame's name where the scene takes one; empty: its
// default) and the scene's own files by key (SceneWriter::files).
struct SceneFiles {
  std::string out, truth, name;
  std::map<std::string, std::string> extra;  // empty value: the scene's default
};

// A synthetic scene a pipeline can write (`orchardlab-cli synth NAME`): its
// options are described like parameters (CLI flags --key, '_' as '-').
struct SceneWriter {
  std::string name, help;
  std::string outHelp;  // what --out names: a file or a folder
  ParamSpecList options;
  std::vector<OutputFile> files;  // further files it writes (--KEY PATH)
  // Writes the scene; returns a line for the user.
  std::function<std::string(const ParamSet& options, const SceneFiles& files)> write;
};

struct StageInfo {
  std::string id, label;
  std::vector<std::string> keys;  // the parameters it owns
};
template <class Frame>
std::vector<StageInfo> stageInfos(const Pipeline<Frame>& pipeline) {
  std::vector<StageInfo> out;
  for (const auto& s : pipeline.stages()) {
    StageInfo info{s.id, s.label, {}};
    for (const auto& spec : s.params) info.keys.push_back(spec.key);
    out.push_back(std::move(info));
  }
  return out;
}

struct SweepPoint {
  double value = 0;
  Evaluation evaluation;  // accumulated over the annotated frames
};

class PipelineInterface {
 public:
  virtual ~PipelineInterface() = default;

  // Who it is.
  virtual std::string id() const = 0;      // CLI, presets, datasets, sessions: lower case, one word
  virtual std::string title() const = 0;   // "Trunks from shadows"
  virtual std::string paper() const = 0;   // the publication it implements
  virtual std::string inputs() const = 0;  // what a frame is, for `pipelines` and help

  // Its parameters and stages.
  virtual const ParamSpecList& paramSpecs() const = 0;
  virtual std::vector<StageInfo> stages() const = 0;
  ParamSet defaultParams() const { return ParamSet(paramSpecs()); }

  // Its inputs. acceptsFrame decides by the file name alone (folder scans,
  // drag and drop, inferring the pipeline from the inputs).
  virtual bool acceptsFrame(const std::string& path) const = 0;
  // The file is this pipeline's beyond doubt (a naming rule of its own
  // matched), over pipelines that take any file of its type: the GUI opens
  // it there whichever pipeline is shown. Default: no claim.
  virtual bool claimsFrame(const std::string& path) const { return false; }
  // The two above for any frame name, a recording's message among them
  // (io/bag/bag_frames.h: decided by what the message holds): what generic
  // code calls.
  bool accepts(const std::string& path) const;
  bool claims(const std::string& path) const;
  virtual std::vector<CompanionFile> companions() const { return {}; }
  // Files a run can write per frame (--KEY PATH).
  virtual std::vector<OutputFile> outputs() const { return {}; }
  // Parameters the CLI offers as options of their own (--matcher gf, --full)
  // besides --set KEY=VALUE: the ones a user changes on every run.
  virtual std::vector<std::string> optionParams() const { return {}; }
  // Loads the frames (IoError naming the file); filesRead collects every file
  // read, for provenance. With `skipped`, a frame that cannot be read is left
  // out and its error added there (the GUI's dataset: one bad file must not
  // hide the others).
  virtual std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* filesRead,
                                         std::vector<std::string>* skipped = nullptr) const = 0;

  // One line of a frame's results: "12 trees, 31 candidates".
  virtual std::string resultSummary(const nlohmann::json& results) const = 0;

  // Scoring.
  virtual double defaultMatchRadius() const = 0;
  virtual std::string evaluationTitle() const = 0;  // "Tree detection performance"
  // Adds a frame's evaluation to a total (an empty total becomes it).
  virtual void accumulate(Evaluation& total, const Evaluation& frame) const = 0;
  virtual EvaluationText evaluationText(const Evaluation& e) const = 0;
  // The Markdown table with a "### title" heading (the CLI's output).
  virtual std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const = 0;
  virtual MetricList metrics(const Evaluation& e) const = 0;
  // Scores one frame of an existing results JSON; orchard::Error when the
  // pipeline cannot (default).
  virtual Evaluation scoreResults(const nlohmann::json& frameResults, const FrameTruth& truth,
                                  double matchRadius) const;

  // Sweeps: the CSV of a sweep, the best point (-1: none) and a line about it.
  virtual std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) const = 0;
  virtual int bestSweepPoint(const std::vector<SweepPoint>& points) const = 0;
  virtual std::string bestSweepText(const SweepPoint& point) const = 0;  // "Total F1 0.93"
  // The two metrics of the sweep's trade-off chart, x then y (e.g. recall,
  // precision), and the one the best point is chosen by, as (group, key).
  using MetricRef = std::pair<std::string, std::string>;
  virtual std::pair<MetricRef, MetricRef> tradeOff() const = 0;
  virtual MetricRef sweepScore() const = 0;
  virtual std::string defaultSweepKey() const = 0;  // the parameter a sweep starts on

  // The built-in demo: synthetic scenes run and scored, printed to `out`.
  virtual void demo(const DemoRequest& request, std::ostream& out) const = 0;
  // Its part of the ground-truth sidecar (annotation/frame_truth.h): the
  // objects it owns, under its keys. readTruth throws the JsonFields error
  // naming the file, entry and field; writeTruth refuses (IoError naming
  // `origin`) values that would not load back. Default: it owns none.
  virtual void readTruth(const JsonFields& root, long long schemaVersion, FrameTruth& truth) const;
  virtual void writeTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) const;
  // Rounds its objects' numbers to what an annotation can mean (positions to
  // 1 mm, diameters to 0.1 mm, pixels to 0.1 px: annotation/frame_truth.h),
  // applied before writeTruth and by the GUI to every edit, so a sidecar
  // holds no floating-point noise and the open document equals its file.
  // Default: nothing to round.
  virtual void roundTruth(FrameTruth& truth) const;
  // Files its part of the sidecar refers to (the stereo masks' PNGs), written
  // atomically beside the sidecar at `sidecarPath` before it. Default: none.
  virtual void saveTruthFiles(const FrameTruth& truth, const std::string& sidecarPath) const;
  // The files saveTruthFiles writes under names derived from `sidecarPath`
  // (not those a truth names itself): removed with the sidecar when it is
  // an autosave that was committed. Default: none.
  virtual std::vector<std::string> truthFilesNamedAfter(const std::string& sidecarPath) const;

  // Ground truth a frame comes with other than its sidecar (the GRAP
  // recordings' annotations), for the GUI to offer until a sidecar exists;
  // `rgbd` is the frame's images when it has them. Default: none.
  virtual std::optional<FrameTruth> truthBeside(const std::string& framePath, const RgbdFrame* rgbd) const;

  // A frame the GUI opens that is neither a cloud nor an RGB-D frame (a
  // stereo pair): the pipeline's own input, which its workbench casts back.
  // Empty (default): the loader reads the file as a cloud or an RGB-D frame.
  // Throws IoError naming the file.
  virtual std::any openFrame(const std::string& path) const;

  // The synthetic scenes it can write (none by default).
  virtual std::vector<SceneWriter> scenes() const { return {}; }
};

// A batch: every frame run once (or `repeat` times for timings), the
// annotated ones scored; each frame is released after it ran.
struct BatchFrame {
  std::string name;
  nlohmann::json results;
  std::optional<Evaluation> evaluation;
  std::string error;  // a failed frame: its frameError() message, no results
};
struct BatchResult {
  std::vector<BatchFrame> frames;
  std::optional<Evaluation> total;  // over the annotated frames
  int annotated() const;
  int failed() const;
};
// What a batch does when a frame's run throws orchard::Error: stop, with the
// error naming the frame (demos, tests), or record it in that frame's entry
// and go on with the others (the CLI's run and eval; --fail-fast stops).
enum class OnFrameError { Stop, Record };
// Called after each frame has run, before it is released (e.g. to draw it).
using BatchFrameCallback = std::function<void(std::size_t index)>;
BatchResult runBatch(const PipelineInterface& pipeline, FrameSet& frames, const ParamSet& params, int repeat,
                     double matchRadius, const CancelToken& cancel = {}, const BatchFrameCallback& onFrame = {},
                     OnFrameError onError = OnFrameError::Stop);
// Frames that could not even be loaded (load()'s `skipped` messages), added
// as failed entries so the results list every frame asked for.
void addLoadFailures(BatchResult& result, const std::vector<std::string>& skipped);
// {"frames": [results + "file" + "evaluation", or "file" + "error"],
//  "failed": count (when any), "evaluation": total}
nlohmann::json batchJson(const PipelineInterface& pipeline, const BatchResult& result);
// Per-frame (annotated only, by file name) and total tables.
MetricsExport batchMetricsExport(const PipelineInterface& pipeline, const BatchResult& result,
                                 const std::string& title, nlohmann::json provenance);

// A batch with the pipeline's own evaluation type, for its tests and
// benchmarks: typedBatch<TrunkEvaluation>(pipeline, runBatch(...)).
template <class Eval>
struct TypedBatchResult {
  struct Frame {
    std::string name;
    nlohmann::json results;
    std::optional<Eval> evaluation;
  };
  std::vector<Frame> frames;
  std::optional<Eval> total;  // over the frames that have ground truth
  nlohmann::json toJson() const { return batchJson(*pipeline, erased); }  // {"frames": [...], "evaluation": ...}

  const PipelineInterface* pipeline = nullptr;
  BatchResult erased;
};
template <class Eval>
TypedBatchResult<Eval> typedBatch(const PipelineInterface& pipeline, BatchResult batch) {
  TypedBatchResult<Eval> out;
  const auto typed = [](const std::optional<Evaluation>& e) {
    return e ? std::optional<Eval>(std::any_cast<const Eval&>(*e)) : std::nullopt;
  };
  for (const auto& f : batch.frames) out.frames.push_back({f.name, f.results, typed(f.evaluation)});
  out.total = typed(batch.total);
  out.pipeline = &pipeline;
  out.erased = std::move(batch);
  return out;
}

// Called after each (value, frame) run with the number done and the total.
using SweepProgress = std::function<void(int done, int total)>;
// Runs the annotated frames at each value of `key` (an error if none is
// annotated, or a value is out of the parameter's range) and scores them.
// Frames keep their caches across values, so only the stages from the swept
// parameter's on re-run; cancellable between frames.
std::vector<SweepPoint> sweepParameter(const PipelineInterface& pipeline, FrameSet& frames, const ParamSet& params,
                                       const std::string& key, const SweepRange& range, double matchRadius,
                                       const CancelToken& cancel = {}, const SweepProgress& progress = {});

}  // namespace orchard
