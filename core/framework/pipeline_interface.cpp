#include "framework/pipeline_interface.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "annotation/frame_truth.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"

namespace orchard {

double metricValue(const MetricList& metrics, const std::string& group, const std::string& key) {
  for (const Metric& m : metrics)
    if (m.group == group && m.key == key) return m.value;
  return NAN;
}

Evaluation PipelineInterface::scoreResults(const nlohmann::json&, const FrameTruth&, double) const {
  throw Error("the " + id() + " pipeline does not score results files; run `eval DATASET` instead");
}

void FrameSet::writeOutput(std::size_t, const std::string& key, const std::string& path) const {
  throw IoError(path, "this pipeline writes no --" + key + " output");
}

std::any PipelineInterface::openFrame(const std::string&) const { return {}; }

bool PipelineInterface::accepts(const std::string& path) const { return acceptsFrame(bag::frameStandIn(path)); }
bool PipelineInterface::claims(const std::string& path) const { return claimsFrame(bag::frameStandIn(path)); }

void PipelineInterface::readTruth(const JsonFields&, long long, FrameTruth&) const {}
void PipelineInterface::writeTruth(const FrameTruth&, nlohmann::ordered_json&, const std::string&) const {}
void PipelineInterface::roundTruth(FrameTruth&) const {}
void PipelineInterface::saveTruthFiles(const FrameTruth&, const std::string&) const {}

std::vector<std::string> PipelineInterface::truthFilesNamedAfter(const std::string&) const { return {}; }

std::optional<FrameTruth> PipelineInterface::truthBeside(const std::string&, const RgbdFrame*) const {
  return std::nullopt;
}

namespace {
constexpr const char* kFrameOf = " (frame ";
}

std::string frameError(const std::string& file, std::size_t index, std::size_t count, const std::string& what) {
  const std::string where = count > 1 ? file + kFrameOf + std::to_string(index + 1) + " of " + std::to_string(count) + ")"
                                      : file;
  if (what.rfind(file + ": ", 0) == 0) return count > 1 ? where + what.substr(file.size()) : what;
  return where + ": " + what;
}

std::string frameErrorFile(const std::string& message) {
  const std::size_t of = message.find(kFrameOf);
  if (of != std::string::npos) return message.substr(0, of);
  const std::size_t colon = message.find(": ");
  return colon == std::string::npos ? "" : message.substr(0, colon);
}

int BatchResult::annotated() const {
  int n = 0;
  for (const auto& f : frames) n += f.evaluation.has_value();
  return n;
}

int BatchResult::failed() const {
  int n = 0;
  for (const auto& f : frames) n += !f.error.empty();
  return n;
}

void addLoadFailures(BatchResult& result, const std::vector<std::string>& skipped) {
  // Each goes back to its place in the run ("(frame 2 of 3)"): the loaded
  // frames keep their order, so the k-th failure of index i sits at i - 1.
  for (const std::string& message : skipped) {
    std::size_t at = result.frames.size();
    const std::size_t of = message.find(kFrameOf);
    if (of != std::string::npos) at = std::min<std::size_t>(at, std::strtoull(message.c_str() + of + 8, nullptr, 10) - 1);
    result.frames.insert(result.frames.begin() + static_cast<std::ptrdiff_t>(at),
                         BatchFrame{frameErrorFile(message), nullptr, std::nullopt, message});
  }
}

BatchResult runBatch(const PipelineInterface& pipeline, FrameSet& frames, const ParamSet& params, int repeat,
                     double matchRadius, const CancelToken& cancel, const BatchFrameCallback& onFrame,
                     OnFrameError onError) {
  BatchResult out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    BatchFrame f{frames.name(i), nullptr, std::nullopt, ""};
    try {
      f.results = frames.run(i, params, repeat, cancel);
      f.evaluation = frames.evaluate(i, matchRadius);
    } catch (const Error& e) {
      f.error = frameError(f.name, i, frames.size(), e.what());
      frames.release(i);
      if (onError == OnFrameError::Stop) throw Error(f.error);
      out.frames.push_back(std::move(f));
      continue;
    }
    if (f.evaluation) {
      if (!out.total) out.total.emplace();
      pipeline.accumulate(*out.total, *f.evaluation);
    }
    if (onFrame) onFrame(i);
    frames.release(i);
    out.frames.push_back(std::move(f));
  }
  return out;
}

nlohmann::json batchJson(const PipelineInterface& pipeline, const BatchResult& result) {
  nlohmann::json list = nlohmann::json::array();
  int failed = 0;
  for (const auto& f : result.frames) {
    if (!f.error.empty()) {
      list.push_back({{"file", f.name}, {"error", f.error}});
      ++failed;
      continue;
    }
    nlohmann::json j = f.results;
    j["file"] = f.name;
    if (f.evaluation) j["evaluation"] = pipeline.evaluationText(*f.evaluation).json;
    list.push_back(std::move(j));
  }
  nlohmann::json out = {{"frames", list}};
  if (failed > 0) out["failed"] = failed;
  if (result.total) out["evaluation"] = pipeline.evaluationText(*result.total).json;
  return out;
}

MetricsExport batchMetricsExport(const PipelineInterface& pipeline, const BatchResult& result,
                                 const std::string& title, nlohmann::json provenance) {
  MetricsExport m;
  m.title = title;
  m.provenance = std::move(provenance);
  if (result.total) m.total = pipeline.evaluationText(*result.total);
  for (const auto& f : result.frames)
    if (f.evaluation)
      m.frames.emplace_back(std::filesystem::path(f.name).filename().string(), pipeline.evaluationText(*f.evaluation));
  return m;
}

std::vector<SweepPoint> sweepParameter(const PipelineInterface& pipeline, FrameSet& frames, const ParamSet& params,
                                       const std::string& key, const SweepRange& range, double matchRadius,
                                       const CancelToken& cancel, const SweepProgress& progress) {
  const ParamSpec& spec = params.spec(key);  // throws for an unknown key
  const std::vector<double> values = range.values();
  for (double v : values) spec.validate(v);
  // Frames nobody has annotated yet cannot be scored; the sweep uses the rest.
  std::vector<std::size_t> scored;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames.hasTruth(i)) scored.push_back(i);
  if (scored.empty())
    throw Error("a sweep needs ground truth, and none of the " + std::to_string(frames.size()) + " frames has any");
  const int total = static_cast<int>(values.size() * scored.size());
  std::vector<SweepPoint> out;
  ParamSet p = params;
  for (double v : values) {
    cancel.check();
    p.set(key, v);
    SweepPoint point{v, {}};
    for (std::size_t n = 0; n < scored.size(); ++n) {
      cancel.check();
      frames.run(scored[n], p, 1, cancel);  // upstream of `key` comes from the cache
      if (auto e = frames.evaluate(scored[n], matchRadius)) pipeline.accumulate(point.evaluation, *e);
      if (progress) progress(static_cast<int>(out.size() * scored.size() + n + 1), total);
    }
    out.push_back(std::move(point));
  }
  return out;
}

}  // namespace orchard
