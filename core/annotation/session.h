#pragma once
// A session ("project") file, *.orchardlab: everything needed to reopen a piece
// of work -- the pipeline, the frames (or the dataset they came from), the
// current frame, the parameter values and seed, and the GUI's view state.
//   {"schema_version": 1, "kind": "orchardlab-session", "pipeline": "<id>",
//    "dataset": "data/orchardlab-dataset.json" | "", "frames": ["data/a.pcd", ...],
//    "current": 0, "params": {preset}, "view": {...}}
// Paths are written relative to the session file, so a project folder can be
// moved as a whole. Annotations are not copied in: they live in each frame's
// sidecar (the one place they are stored), which the GUI saves together with
// the session.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace orchard {

struct Session {
  std::string pipeline;
  std::string dataset;              // file or folder the frames came from, or empty
  std::vector<std::string> frames;  // absolute after loading
  int current = 0;                  // index into frames
  nlohmann::json params = nlohmann::json::object();  // ParamSet::toJson form
  nlohmann::json view = nlohmann::json::object();    // owned by the GUI, opaque here
};

constexpr int kSessionSchemaVersion = 1;

Session loadSession(const std::string& path);  // IoError naming the file and field
void saveSession(const Session& session, const std::string& path);  // atomic

}  // namespace orchard
