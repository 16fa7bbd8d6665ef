#include "eval/trunk_truth.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "framework/atomic_file.h"
#include "framework/errors.h"

namespace orchard {
namespace {

using nlohmann::json;

// nlohmann prefixes every message with "[json.exception.parse_error.101] ";
// the user needs the line/column part, not the library's error id.
std::string stripJsonPrefix(const std::string& what) {
  if (!what.empty() && what[0] == '[') {
    const auto close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

// Reads one numeric field of trunks[index]; every failure names the entry and
// the field so a hand-edited annotation can be fixed without guessing.
double readNumber(const json& entry, const std::string& where, const char* field,
                  const std::string& path) {
  const std::string name = where + "." + field;
  const auto it = entry.find(field);
  if (it == entry.end()) throw IoError(path, name + ": missing");
  if (!it->is_number()) throw IoError(path, name + ": expected a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw IoError(path, name + ": not a finite number");
  return v;
}

void checkSchemaVersion(const json& root, const std::string& path) {
  const auto it = root.find("schema_version");
  if (it == root.end())
    throw IoError(path, "missing schema_version (not an OrchardLab trunk ground truth file?)");
  if (!it->is_number_integer()) throw IoError(path, "schema_version: expected an integer");
  const auto version = it->get<long long>();
  if (version > kTrunkTruthSchemaVersion)
    throw IoError(path, "written by a newer OrchardLab (schema " + std::to_string(version) +
                            "; this version reads " + std::to_string(kTrunkTruthSchemaVersion) +
                            ")");
  if (version < 1) throw IoError(path, "schema_version: invalid value " + std::to_string(version));
}

TrunkTruth readTrunk(const json& entry, std::size_t index, const std::string& path) {
  const std::string where = "trunks[" + std::to_string(index) + "]";
  if (!entry.is_object()) throw IoError(path, where + ": expected an object");
  TrunkTruth t;
  t.x = readNumber(entry, where, "x", path);
  t.y = readNumber(entry, where, "y", path);
  t.diameter = readNumber(entry, where, "diameter", path);
  if (t.diameter < 0)
    throw IoError(path, where + ".diameter: negative (" + std::to_string(t.diameter) + " m)");
  // Older annotations carry no "visible": every listed trunk was meant to be seen.
  const auto vis = entry.find("visible");
  if (vis != entry.end()) {
    if (!vis->is_boolean()) throw IoError(path, where + ".visible: expected true or false");
    t.visible = vis->get<bool>();
  }
  return t;
}

}  // namespace

TrunkGroundTruth loadTrunkTruth(const std::string& path) {
  const std::string text = readFile(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    // Also catches number overflow ("1e999"), which nlohmann reports as out_of_range.
    throw IoError(path, "invalid JSON: " + stripJsonPrefix(e.what()));
  }
  if (!root.is_object()) throw IoError(path, "expected a JSON object at the top level");
  checkSchemaVersion(root, path);

  // Positions are only meaningful in the ground frame; a file in another frame
  // would silently score every detection as a miss, so refuse it.
  const auto frame = root.find("frame");
  if (frame != root.end()) {
    if (!frame->is_string()) throw IoError(path, "frame: expected a string");
    if (frame->get<std::string>() != "ground")
      throw IoError(path, "frame: expected \"ground\", got \"" + frame->get<std::string>() + "\"");
  }

  TrunkGroundTruth truth;
  const auto source = root.find("source");
  if (source != root.end()) {
    if (!source->is_string()) throw IoError(path, "source: expected a string");
    truth.source = source->get<std::string>();
  }

  const auto trunks = root.find("trunks");
  if (trunks == root.end()) throw IoError(path, "missing \"trunks\"");
  if (!trunks->is_array()) throw IoError(path, "trunks: expected an array");
  truth.trunks.reserve(trunks->size());
  for (std::size_t i = 0; i < trunks->size(); ++i) truth.trunks.push_back(readTrunk((*trunks)[i], i, path));
  return truth;
}

void saveTrunkTruth(const TrunkGroundTruth& truth, const std::string& path) {
  // Refuse to write what loadTrunkTruth would reject (nlohmann writes NaN as
  // null): a saved annotation must always load back.
  for (std::size_t i = 0; i < truth.trunks.size(); ++i) {
    const TrunkTruth& t = truth.trunks[i];
    const std::string where = "trunks[" + std::to_string(i) + "]";
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.diameter))
      throw IoError(path, "not saved: " + where + " has a non-finite value");
    if (t.diameter < 0) throw IoError(path, "not saved: " + where + ".diameter is negative");
  }

  // ordered_json keeps the documented key order, so diffs of annotation files
  // stay readable.
  nlohmann::ordered_json root;
  root["schema_version"] = kTrunkTruthSchemaVersion;
  root["frame"] = "ground";
  root["source"] = truth.source;
  auto trunks = nlohmann::ordered_json::array();
  for (const TrunkTruth& t : truth.trunks) {
    nlohmann::ordered_json e;
    e["x"] = t.x;  // nlohmann writes doubles with round-trip precision
    e["y"] = t.y;
    e["diameter"] = t.diameter;
    e["visible"] = t.visible;
    trunks.push_back(std::move(e));
  }
  root["trunks"] = std::move(trunks);
  writeFileAtomically(path, root.dump(2) + "\n");
}

}  // namespace orchard
