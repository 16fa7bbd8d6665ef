#include "annotation/session.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/json_fields.h"

namespace orchard {
namespace fs = std::filesystem;
namespace {

std::string resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  const fs::path path(p);
  return (path.is_absolute() ? path : base / path).lexically_normal().string();
}

std::string relative(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  const fs::path rel = fs::absolute(p).lexically_normal().lexically_relative(base);
  return rel.empty() ? p : rel.generic_string();
}

}  // namespace

Session loadSession(const std::string& path) {
  const JsonFields root = JsonFields::parse(readFile(path), path);
  root.schemaVersion(kSessionSchemaVersion, "an OrchardLab session");
  const std::string kind = root.string("kind", "orchardlab-session");
  if (kind != "orchardlab-session") root.fail("kind", "expected \"orchardlab-session\", got \"" + kind + "\"");
  const fs::path base = fs::absolute(path).parent_path();
  Session s;
  s.pipeline = root.requiredString("pipeline");
  s.dataset = resolve(base, root.string("dataset", ""));
  const auto& frames = root.raw().find("frames");
  if (frames == root.raw().end() || !frames->is_array()) root.fail("frames", "expected an array of file names");
  for (std::size_t i = 0; i < frames->size(); ++i) {
    if (!(*frames)[i].is_string()) root.fail("frames[" + std::to_string(i) + "]", "expected a file name");
    s.frames.push_back(resolve(base, (*frames)[i].get<std::string>()));
  }
  const double current = root.has("current") ? root.number("current") : 0;
  // Range before the cast: a double outside int's range cast to int is undefined
  // behaviour, and "current": 1e300 with no frames passed the bound above.
  if (current < 0 || (current >= static_cast<double>(s.frames.size()) && !s.frames.empty()) ||
      current > static_cast<double>(std::numeric_limits<int>::max()) || current != std::floor(current))
    root.fail("current", "expected a frame index below " + std::to_string(s.frames.size()));
  s.current = static_cast<int>(current);
  s.params = root.object("params", false).raw();
  s.view = root.object("view", false).raw();
  return s;
}

void saveSession(const Session& session, const std::string& path) {
  const fs::path base = fs::absolute(path).parent_path();
  nlohmann::ordered_json root;
  root["schema_version"] = kSessionSchemaVersion;
  root["kind"] = "orchardlab-session";
  root["pipeline"] = session.pipeline;
  root["dataset"] = relative(base, session.dataset);
  auto frames = nlohmann::ordered_json::array();
  for (const std::string& f : session.frames) frames.push_back(relative(base, f));
  root["frames"] = std::move(frames);
  root["current"] = session.current;
  root["params"] = session.params;
  root["view"] = session.view;
  writeFileAtomically(path, root.dump(2) + "\n");
}

}  // namespace orchard
