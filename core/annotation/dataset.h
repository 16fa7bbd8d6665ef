#pragma once
// A dataset: the frames of one pipeline with their ground-truth sidecars, as a
// folder-level file "orchardlab-dataset.json" (paths relative to it):
//   {"schema_version": 1, "kind": "orchardlab-dataset", "pipeline": "<id>",
//    "frames": [{"frame": "row1/scene_000.pcd", "truth": "row1/scene_000.truth.json"}]}
// A folder without that file is a dataset too: its frame files, sorted by
// name, each with the sidecar beside it ("scene.pcd" -> "scene.truth.json").
// `orchardlab-cli eval DATASET`, `sweep DATASET` and the GUI all open datasets
// through openDataset, so a folder means the same thing everywhere.
#include <string>
#include <vector>

namespace orchard {

struct DatasetFrame {
  std::string frame;  // absolute or as given; resolved against the dataset folder
  std::string truth;  // the sidecar; it may not exist yet (frame not annotated)
};

struct Dataset {
  std::string path;      // the dataset file, or the folder when scanned
  std::string pipeline;  // a registered pipeline id (registry/pipelines.h)
  std::vector<DatasetFrame> frames;
};

inline constexpr const char* kDatasetFileName = "orchardlab-dataset.json";
constexpr int kDatasetSchemaVersion = 1;

Dataset loadDataset(const std::string& file);  // IoError naming the file and the field
// Writes frame and truth paths relative to the file's folder; atomic.
void saveDataset(const Dataset& dataset, const std::string& file);
// Frame files of a pipeline in a folder (not recursive), sorted. IoError when
// the folder does not exist or holds no frame.
Dataset scanDatasetFolder(const std::string& folder, const std::string& pipeline);
// A dataset file, a folder holding kDatasetFileName, or any folder (scanned).
// A file's own "pipeline" must agree with `pipeline` when both are given.
Dataset openDataset(const std::string& fileOrFolder, const std::string& pipeline);
// Whether a file name is a frame of that pipeline (for scans and drag and drop).
bool isFrameFile(const std::string& pipeline, const std::string& path);

}  // namespace orchard
