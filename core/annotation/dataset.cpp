#include "annotation/dataset.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "annotation/frame_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/json_fields.h"
#include "registry/pipelines.h"

namespace orchard {
namespace fs = std::filesystem;
namespace {

std::string resolve(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : base / path).lexically_normal().string();
}

std::string relative(const fs::path& base, const std::string& p) {
  const fs::path rel = fs::path(p).lexically_relative(base);
  return rel.empty() ? p : rel.generic_string();
}

void checkPipeline(const std::string& pipeline, const std::string& origin) {
  if (!findPipeline(pipeline))
    throw IoError(origin, "pipeline: unknown pipeline \"" + pipeline + "\" (expected one of " + pipelineIds() + ")");
}

}  // namespace

bool isFrameFile(const std::string& pipeline, const std::string& path) {
  return pipelineById(pipeline).accepts(path);
}

Dataset loadDataset(const std::string& file) {
  const JsonFields root = JsonFields::parse(readFile(file), file);
  root.schemaVersion(kDatasetSchemaVersion, "an OrchardLab dataset file");
  const std::string kind = root.string("kind", "orchardlab-dataset");
  if (kind != "orchardlab-dataset") root.fail("kind", "expected \"orchardlab-dataset\", got \"" + kind + "\"");
  Dataset d;
  d.path = file;
  d.pipeline = root.requiredString("pipeline");
  checkPipeline(d.pipeline, file);
  const fs::path base = fs::path(file).parent_path();
  root.forEachObject("frames", [&](const JsonFields& f) {
    DatasetFrame frame;
    frame.frame = resolve(base, f.requiredString("frame"));
    const std::string truth = f.string("truth", "");
    frame.truth = truth.empty() ? sidecarPathFor(frame.frame) : resolve(base, truth);
    d.frames.push_back(std::move(frame));
  });
  if (d.frames.empty()) throw IoError(file, "frames: the dataset lists no frame");
  return d;
}

void saveDataset(const Dataset& dataset, const std::string& file) {
  checkPipeline(dataset.pipeline, file);
  const fs::path base = fs::absolute(fs::path(file)).parent_path();
  nlohmann::ordered_json root;
  root["schema_version"] = kDatasetSchemaVersion;
  root["kind"] = "orchardlab-dataset";
  root["pipeline"] = dataset.pipeline;
  auto frames = nlohmann::ordered_json::array();
  for (const DatasetFrame& f : dataset.frames)
    frames.push_back({{"frame", relative(base, fs::absolute(f.frame).string())},
                      {"truth", relative(base, fs::absolute(f.truth).string())}});
  root["frames"] = std::move(frames);
  writeFileAtomically(file, root.dump(2) + "\n");
}

Dataset scanDatasetFolder(const std::string& folder, const std::string& pipeline) {
  checkPipeline(pipeline, folder);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw IoError(folder, "not a folder");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file() && isFrameFile(pipeline, entry.path().string()))
      files.push_back(entry.path().lexically_normal().string());
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw IoError(folder, "it is a directory, and none of its files is a frame of the " + pipeline + " pipeline");
  Dataset d;
  d.path = folder;
  d.pipeline = pipeline;
  for (const std::string& f : files) d.frames.push_back({f, sidecarPathFor(f)});
  return d;
}

Dataset openDataset(const std::string& fileOrFolder, const std::string& pipeline) {
  std::error_code ec;
  if (fs::is_directory(fileOrFolder, ec)) {
    const fs::path file = fs::path(fileOrFolder) / kDatasetFileName;
    if (!fs::exists(file, ec)) return scanDatasetFolder(fileOrFolder, pipeline);
    return openDataset(file.string(), pipeline);
  }
  if (!fs::exists(fileOrFolder, ec)) throw IoError(fileOrFolder, "no such file or folder");
  Dataset d = loadDataset(fileOrFolder);
  if (!pipeline.empty() && d.pipeline != pipeline)
    throw IoError(fileOrFolder, "pipeline: the dataset is for " + d.pipeline + ", not " + pipeline);
  return d;
}

}  // namespace orchard
