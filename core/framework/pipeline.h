#pragma once
// A pipeline is an ordered list of stages over one Frame type. The Frame holds
// the frame's input and every stage's typed output, so it doubles as the cache:
// re-running after a parameter change recomputes only the first stage whose
// parameters (or upstream results) changed, and everything after it.
//
// The CLI, the GUI's worker thread, tests and benchmarks all run this code.
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/stage_report.h"

namespace orchard {

// Per-frame cache bookkeeping. A frame's owner calls inputChanged() after
// replacing the input, which invalidates every stage.
struct StageCache {
  std::uint64_t inputGeneration = 1;
  std::vector<std::uint64_t> keys;  // key of each stage whose output is valid
  std::vector<StageReport> reports;  // the report of the run that produced it
  void inputChanged() {
    ++inputGeneration;
    keys.clear();
    reports.clear();
  }
};

// What a stage sees of the parameter set: only its own parameters and those of
// the stages before it, so that the cache key (which covers exactly those) can
// never miss a dependency. Reading a later stage's parameter is a programming
// error and throws.
class StageParams {
 public:
  StageParams(const ParamSet& all, int visibleCount) : all_(all), visible_(visibleCount) {}
  double real(const std::string& key) const { return all_.valueAt(check(key)); }
  long long integer(const std::string& key) const { return all_.integer(keyChecked(key)); }
  bool flag(const std::string& key) const { return all_.valueAt(check(key)) != 0.0; }
  const std::string& choice(const std::string& key) const { return all_.choice(keyChecked(key)); }
  const ParamSet& all() const { return all_; }

 private:
  int check(const std::string& key) const;
  const std::string& keyChecked(const std::string& key) const {
    check(key);
    return key;
  }
  const ParamSet& all_;
  int visible_;
};

struct StageContext {
  const StageParams& params;
  const CancelToken& cancel;
  StageReport& report;
};

template <class Frame>
struct StageDef {
  std::string id;
  std::string label;
  ParamSpecList params;  // described here, once
  std::function<void(StageContext&, Frame&)> run;
};

struct RunReport {
  std::vector<StageReport> stages;
  int firstRecomputed = -1;  // index of the first stage that ran (not reused); -1: all reused
  double totalMs() const {
    double t = 0;
    for (const auto& s : stages) t += s.ms;
    return t;
  }
};

std::uint64_t hashCombine(std::uint64_t seed, std::uint64_t value);
std::uint64_t hashDouble(double v);
double medianOf(std::vector<double> values);  // NaN when empty

// A run's stages for results files: adds "stages" [{id, label, ms, reused,
// counts}] and "timings_ms" {id: ms, ..., "total"} to `results`.
void addRunReportJson(const RunReport& report, nlohmann::json& results);

// Timing a pipeline: the last of several whole runs, with each stage's time
// replaced by its median over the runs, and the median of the runs' totals
// (not the sum of the medians).
struct RepeatedRun {
  RunReport report;
  double medianTotalMs = 0;
  int repeat = 1;
};
// Sets results' "timings_ms"."total" (the median of the runs' totals, or the
// one run's) and "repeat".
void addRepeatJson(const RepeatedRun& run, nlohmann::json& results);

template <class Frame>
class Pipeline {
 public:
  Pipeline(std::string name, std::vector<StageDef<Frame>> stages)
      : name_(std::move(name)), stages_(std::move(stages)) {
    for (const auto& s : stages_) {
      ends_.push_back(static_cast<int>(specs_.size()) + static_cast<int>(s.params.size()));
      specs_.insert(specs_.end(), s.params.begin(), s.params.end());
    }
    ParamSet validated(specs_);  // throws if a key is described twice or a default is out of range
  }

  const std::string& name() const { return name_; }
  const std::vector<StageDef<Frame>>& stages() const { return stages_; }
  const ParamSpecList& paramSpecs() const { return specs_; }
  ParamSet defaultParams() const { return ParamSet(specs_); }

  // Runs the whole pipeline `repeat` (>= 1) times, each from scratch.
  RepeatedRun runRepeated(const ParamSet& params, Frame& frame, int repeat, const CancelToken& cancel = {}) const {
    RepeatedRun out;
    out.repeat = repeat < 1 ? 1 : repeat;
    std::vector<RunReport> runs;
    for (int r = 0; r < out.repeat; ++r) {
      frame.cache.inputChanged();
      runs.push_back(run(params, frame, cancel));
    }
    out.report = runs.back();
    std::vector<double> totals;
    for (const auto& r : runs) totals.push_back(r.totalMs());
    for (std::size_t s = 0; s < out.report.stages.size(); ++s) {
      std::vector<double> ms;
      for (const auto& r : runs) ms.push_back(r.stages[s].ms);
      out.report.stages[s].ms = medianOf(ms);
    }
    out.medianTotalMs = medianOf(totals);
    return out;
  }

  // A frame's run for a batch: once with the cache (repeat <= 1), or
  // `repeat` whole runs from scratch for timings (runRepeated).
  RepeatedRun runTimed(const ParamSet& params, Frame& frame, int repeat, const CancelToken& cancel = {}) const {
    if (repeat > 1) return runRepeated(params, frame, repeat, cancel);
    RepeatedRun out;
    out.report = run(params, frame, cancel);
    out.medianTotalMs = out.report.totalMs();
    return out;
  }

  // Index of the stage that owns a parameter (the first stage a change re-runs).
  int stageOf(const std::string& key) const {
    for (std::size_t i = 0; i < specs_.size(); ++i)
      if (specs_[i].key == key) return stageIndexOfSpec(static_cast<int>(i));
    return -1;
  }

  // Runs every stage, reusing cached outputs whose key is unchanged. A stage that
  // throws (or is cancelled) invalidates itself and everything after it.
  RunReport run(const ParamSet& params, Frame& frame, const CancelToken& cancel = {}) const {
    StageCache& cache = frame.cache;
    RunReport out;
    std::uint64_t key = hashCombine(0x0CA11ED, cache.inputGeneration);
    for (std::size_t i = 0; i < stages_.size(); ++i) {
      const int begin = i == 0 ? 0 : ends_[i - 1];
      for (int p = begin; p < ends_[i]; ++p) key = hashCombine(key, hashDouble(params.valueAt(p)));
      if (i < cache.keys.size() && cache.keys[i] == key) {
        StageReport reused = cache.reports[i];
        reused.reused = true;
        out.stages.push_back(std::move(reused));
        continue;
      }
      cache.keys.resize(i);
      cache.reports.resize(i);
      if (out.firstRecomputed < 0) out.firstRecomputed = static_cast<int>(i);
      cancel.check();
      StageReport report;
      report.id = stages_[i].id;
      report.label = stages_[i].label;
      StageParams view(params, ends_[i]);
      StageContext ctx{view, cancel, report};
      const auto t0 = std::chrono::steady_clock::now();
      stages_[i].run(ctx, frame);
      report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      cache.keys.push_back(key);
      cache.reports.push_back(report);
      out.stages.push_back(std::move(report));
    }
    return out;
  }

 private:
  int stageIndexOfSpec(int specIndex) const {
    for (std::size_t i = 0; i < ends_.size(); ++i)
      if (specIndex < ends_[i]) return static_cast<int>(i);
    return -1;
  }
  std::string name_;
  std::vector<StageDef<Frame>> stages_;
  ParamSpecList specs_;
  std::vector<int> ends_;  // one past the last spec index of each stage
};

}  // namespace orchard
