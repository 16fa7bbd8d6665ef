#include "batch/stored_batch.h"

#include <chrono>
#include <filesystem>

#include "framework/errors.h"
#include "framework/provenance.h"

namespace orchard {
namespace fs = std::filesystem;

namespace {

std::string absolute(const std::string& path) {
  if (path.empty()) return path;
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

// One frame loaded on its own, run, scored: its entry of the results, as
// batchJson() lays out a frame, plus the sidecar it was scored against.
nlohmann::json runOneFrame(const PipelineInterface& p, const BatchManifest& m, std::size_t index,
                           const ParamSet& params, const CancelToken& cancel) {
  const DatasetFrame& f = m.frames[index];
  const auto named = [&](const std::string& what) { return frameError(f.frame, index, m.frames.size(), what); };
  std::vector<std::string> read, unreadable;
  std::unique_ptr<FrameSet> set;
  try {
    set = p.load({FrameFiles{f.frame, f.truth, true, {}}}, &read, &unreadable);
  } catch (const Error& e) {
    return {{"file", f.frame}, {"error", named(e.what())}};
  }
  if (!unreadable.empty()) return {{"file", f.frame}, {"error", named(unreadable.front())}};
  BatchResult r = runBatch(p, *set, params, 1, m.matchRadius, cancel, {}, OnFrameError::Record);
  if (!r.frames.front().error.empty()) return {{"file", f.frame}, {"error", named(r.frames.front().error)}};
  nlohmann::json entry = batchJson(p, r)["frames"][0];
  std::error_code ec;
  if (r.frames.front().evaluation && !f.truth.empty() && fs::exists(f.truth, ec)) entry["truth"] = f.truth;
  return entry;
}

}  // namespace

BatchManifest batchManifest(const PipelineInterface& pipeline, const std::vector<DatasetFrame>& frames,
                            const ParamSet& params, double matchRadius) {
  BatchManifest m;
  m.pipeline = pipeline.id();
  m.params = params.toJson(pipeline.id())["params"];
  m.matchRadius = matchRadius;
  m.version = orchardVersion() + " " + orchardGitCommit();
  for (const DatasetFrame& f : frames) m.frames.push_back({absolute(f.frame), absolute(f.truth)});
  return m;
}

StoredBatchProgress runStoredBatch(const PipelineInterface& pipeline, const BatchStore& store, const ParamSet& params,
                                   const StoredBatchOptions& options, const StoredBatchCallback& onFrame,
                                   const CancelToken& cancel) {
  const BatchManifest& m = store.manifest();
  StoredBatchProgress progress;
  progress.total = options.shard.framesOf(m.frames.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = options.shard.index; i < m.frames.size(); i += options.shard.count) {
    const auto done = store.entry(i);
    if (done && !options.resume)
      throw IoError(store.dir(), "already holds results of shard " + options.shard.text() + " (frame " +
                                     std::to_string(i) + ", " + m.frames[i].frame +
                                     "); --resume continues that run, or give another --out");
    if (done && !done->contains("error")) {
      ++progress.skipped;
      continue;
    }
    todo.push_back(i);
  }
  progress.done = progress.skipped;
  if (onFrame && progress.skipped > 0) onFrame(progress);
  using Clock = std::chrono::steady_clock;
  for (std::size_t i : todo) {
    cancel.check();
    const auto start = Clock::now();
    nlohmann::json entry = runOneFrame(pipeline, m, i, params, cancel);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const bool failed = entry.contains("error");
    const std::string error = failed ? entry["error"].get<std::string>() : "";
    store.store(i, std::move(entry), options.shard, seconds);
    progress.seconds += seconds;
    ++progress.done;
    progress.failed += failed;
    progress.file = m.frames[i].frame;
    progress.error = error;
    if (onFrame) onFrame(progress);
    if (failed && options.failFast) throw Error(error);
  }
  return progress;
}

}  // namespace orchard
