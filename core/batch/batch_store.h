#pragma once
// A batch's output folder, written frame by frame so that a season of frames
// can be run by many processes, killed and resumed, and gathered:
//   DIR/batch.json               the manifest: pipeline, parameters, matching
//                                radius, program version and every frame of
//                                the batch (before sharding), in order
//   DIR/frames/000012.json       frame 12's entry of the results ("file",
//                                "index", "truth", detections, timings,
//                                "evaluation"; or "file", "index", "error"),
//                                written atomically as the frame finishes
//   DIR/index-2-of-4.jsonl       one line per finished frame of shard 2/4
//                                (index, file, status, seconds), appended
// Every shard of one batch may share DIR: the manifest is the same for all
// (written atomically, read back and compared), frame files never collide,
// and each shard appends to its own index (no interleaved lines over NFS).
// The frame files are what counts; an index is a log for people and tools
// (`jq`, `tail -f`), and a line cut by a kill is ignored.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "annotation/dataset.h"
#include "batch/shard.h"

namespace orchard {

struct BatchManifest {
  std::string pipeline;
  nlohmann::json params;     // ParamSet::toJson(pipeline)["params"]
  double matchRadius = 0;
  std::string version;       // orchardVersion() + " " + orchardGitCommit()
  std::vector<DatasetFrame> frames;  // absolute paths

  nlohmann::json toJson() const;
  // IoError naming `origin` and the field.
  static BatchManifest fromJson(const nlohmann::json& j, const std::string& origin);
  // The first way `other` differs, or "": differenceFrom(o, "here", "there")
  // is "parameter t_o: 0.1 here, 0.2 there".
  std::string differenceFrom(const BatchManifest& other, const std::string& here, const std::string& there) const;
};

inline constexpr const char* kBatchManifestName = "batch.json";

class BatchStore {
 public:
  // Creates DIR, DIR/frames and the manifest, or opens DIR when it holds the
  // same batch; IoError naming DIR's manifest and the difference otherwise
  // (another pipeline, parameter, frame list or program version).
  static BatchStore create(const std::string& dir, const BatchManifest& manifest);
  // An existing batch folder (for merge); IoError when it is none.
  static BatchStore open(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const BatchManifest& manifest() const { return manifest_; }
  std::string entryPath(std::size_t index) const;  // DIR/frames/000012.json
  // Frame `index`'s stored entry when a complete one for the manifest's file
  // is there; nullopt when none (or one this batch did not write).
  std::optional<nlohmann::json> entry(std::size_t index) const;
  // Writes the entry atomically, then its line in the shard's index.
  void store(std::size_t index, nlohmann::json entry, const Shard& shard, double seconds) const;

 private:
  BatchStore(std::string dir, BatchManifest manifest) : dir_(std::move(dir)), manifest_(std::move(manifest)) {}
  std::string dir_;
  BatchManifest manifest_;
};

// The frames of several batch folders (the shards of one batch, or one
// folder), in frame order, as `run --out` lays out results: {"pipeline",
// "params", "seed", "match_radius", "frames": [...], "failed", "provenance"}.
// IoError naming the folders when their manifests differ, or naming the
// frames no folder holds (and the shard that should have run them).
nlohmann::json mergeBatches(const std::vector<std::string>& dirs);

}  // namespace orchard
