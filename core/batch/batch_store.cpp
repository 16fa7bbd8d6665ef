#include "batch/batch_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/json_fields.h"
#include "framework/provenance.h"

namespace orchard {
namespace fs = std::filesystem;

namespace {

constexpr int kManifestSchema = 1;
constexpr const char* kManifestKind = "orchardlab-batch";

std::string manifestPath(const std::string& dir) { return (fs::path(dir) / kBatchManifestName).string(); }

// Appends one whole line with a single write(2) on an O_APPEND descriptor,
// so a kill leaves at most a cut last line, never two lines run together.
void appendLine(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, std::string("cannot append to it: ") + std::strerror(errno));
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int err = errno;
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()))
    throw IoError(path, std::string("cannot append to it: ") + std::strerror(n < 0 ? err : ENOSPC));
}

}  // namespace

nlohmann::json BatchManifest::toJson() const {
  nlohmann::json list = nlohmann::json::array();
  for (const DatasetFrame& f : frames) list.push_back({{"file", f.frame}, {"truth", f.truth}});
  return {{"kind", kManifestKind}, {"schema_version", kManifestSchema}, {"pipeline", pipeline},
          {"orchardlab", version}, {"match_radius", matchRadius}, {"params", params}, {"frames", list}};
}

BatchManifest BatchManifest::fromJson(const nlohmann::json& j, const std::string& origin) {
  const JsonFields root(j, "", origin);
  if (root.string("kind", "") != kManifestKind)
    root.fail("kind", "not \"" + std::string(kManifestKind) + "\" (not an OrchardLab batch manifest)");
  root.schemaVersion(kManifestSchema, "batch manifest");
  BatchManifest m;
  m.pipeline = root.requiredString("pipeline");
  m.version = root.requiredString("orchardlab");
  m.matchRadius = root.nonNegative("match_radius");
  if (!j.contains("params") || !j["params"].is_object()) root.fail("params", "expected an object");
  m.params = j["params"];
  root.forEachObject("frames", [&](const JsonFields& f) {
    m.frames.push_back({f.requiredString("file"), f.string("truth", "")});
  });
  return m;
}

std::string BatchManifest::differenceFrom(const BatchManifest& o, const std::string& here,
                                          const std::string& there) const {
  const auto differ = [&](const std::string& what, const std::string& mine, const std::string& theirs) {
    return what + mine + " " + here + ", " + theirs + " " + there;
  };
  if (pipeline != o.pipeline) return differ("pipeline ", pipeline, o.pipeline);
  if (version != o.version) return differ("OrchardLab ", version, o.version);
  if (matchRadius != o.matchRadius)
    return differ("match radius ", nlohmann::json(matchRadius).dump(), nlohmann::json(o.matchRadius).dump());
  for (auto it = params.begin(); it != params.end(); ++it) {
    const auto other = o.params.find(it.key());
    if (other == o.params.end()) return differ("parameter " + it.key() + ": ", it.value().dump(), "none");
    if (*other != it.value()) return differ("parameter " + it.key() + ": ", it.value().dump(), other->dump());
  }
  for (auto it = o.params.begin(); it != o.params.end(); ++it)
    if (!params.contains(it.key())) return differ("parameter " + it.key() + ": ", "none", it.value().dump());
  if (frames.size() != o.frames.size())
    return differ("", std::to_string(frames.size()) + " frames", std::to_string(o.frames.size()));
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].frame != o.frames[i].frame || frames[i].truth != o.frames[i].truth)
      return differ("frame " + std::to_string(i) + ": ", frames[i].frame, o.frames[i].frame);
  return "";
}

BatchStore BatchStore::create(const std::string& dir, const BatchManifest& manifest) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "frames", ec);
  if (ec) throw IoError(dir, "cannot create the batch folder: " + ec.message());
  const std::string path = manifestPath(dir);
  // Shards started together race to create the manifest: each writes its own
  // temporary and links it into place, which only the first can do (link(2)
  // never replaces), then every one reads back and compares, so a shard with
  // other parameters stops before writing a frame.
  if (!fs::exists(path, ec)) {
    const std::string mine = path + "." + std::to_string(::getpid()) + ".orchardlab-tmp";
    writeFileAtomically(mine, manifest.toJson().dump(1) + "\n");
    const bool linked = ::link(mine.c_str(), path.c_str()) == 0 || errno == EEXIST;
    const int err = errno;
    fs::remove(mine, ec);
    if (!linked) throw IoError(path, std::string("cannot create it: ") + std::strerror(err));
  }
  BatchStore existing = open(dir);
  const std::string diff = manifest.differenceFrom(existing.manifest(), "in this run", "in the folder");
  if (!diff.empty())
    throw IoError(path, "holds another batch (" + diff + "); give another --out, or the same parameters and frames");
  return existing;
}

BatchStore BatchStore::open(const std::string& dir) {
  const std::string path = manifestPath(dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "no such batch folder");
  if (!fs::exists(path, ec)) throw IoError(dir, "not a batch folder (no " + std::string(kBatchManifestName) + "; made by `batch --out`)");
  return BatchStore(dir, BatchManifest::fromJson(parseJsonStrict(readFile(path), path), path));
}

std::string BatchStore::entryPath(std::size_t index) const {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.json", index);
  return (fs::path(dir_) / "frames" / name).string();
}

std::optional<nlohmann::json> BatchStore::entry(std::size_t index) const {
  const std::string path = entryPath(index);
  std::error_code ec;
  if (index >= manifest_.frames.size() || !fs::exists(path, ec)) return std::nullopt;
  nlohmann::json j;
  try {
    j = parseJsonStrict(readFile(path), path);
  } catch (const Error&) {
    return std::nullopt;  // not one of ours (written atomically, ours parse): run the frame again
  }
  if (!j.is_object() || j.value("index", -1) != static_cast<long long>(index) ||
      j.value("file", "") != manifest_.frames[index].frame)
    return std::nullopt;
  return j;
}

void BatchStore::store(std::size_t index, nlohmann::json entry, const Shard& shard, double seconds) const {
  entry["index"] = index;
  writeFileAtomically(entryPath(index), entry.dump(1) + "\n");
  const nlohmann::json line = {{"index", index},
                               {"file", manifest_.frames[index].frame},
                               {"status", entry.contains("error") ? "failed" : "ok"},
                               {"seconds", seconds},
                               {"entry", fs::path(entryPath(index)).lexically_relative(dir_).string()}};
  appendLine((fs::path(dir_) / ("index-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".jsonl"))
                 .string(),
             line.dump());
}

nlohmann::json mergeBatches(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw Error("merge: give at least one batch folder");
  std::vector<BatchStore> stores;
  for (const std::string& d : dirs) {
    stores.push_back(BatchStore::open(d));
    const std::string diff = stores.back().manifest().differenceFrom(stores.front().manifest(), "here", "there");
    if (!diff.empty())
      throw IoError(d, "is another batch than " + dirs.front() + " (" + diff + "): shards of one batch only");
  }
  const BatchManifest& m = stores.front().manifest();
  nlohmann::json frames = nlohmann::json::array();
  std::vector<std::size_t> missing;
  int failed = 0;
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    std::optional<nlohmann::json> e;
    for (const BatchStore& s : stores)
      if ((e = s.entry(i))) break;
    if (!e) {
      missing.push_back(i);
      continue;
    }
    failed += e->contains("error");
    frames.push_back(std::move(*e));
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 5; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 5) list += ", ...";
    throw IoError(dirs.size() == 1 ? dirs.front() : dirs.front() + " and the other folders",
                  std::to_string(missing.size()) + " of " + std::to_string(m.frames.size()) +
                      " frames have no result (frame " + list +
                      "): a shard has not finished; run it again with --resume, then merge");
  }
  nlohmann::json out = {{"pipeline", m.pipeline}, {"params", m.params}, {"match_radius", m.matchRadius},
                        {"frames", frames}};
  if (m.params.contains("seed")) out["seed"] = m.params["seed"];
  if (failed > 0) out["failed"] = failed;
  nlohmann::json provenance = {{"orchardlab", m.version}, {"date", utcTimestamp()}, {"merged_from", dirs}};
  out["provenance"] = provenance;
  return out;
}

}  // namespace orchard
