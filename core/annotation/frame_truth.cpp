#include "annotation/frame_truth.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framework/json_fields.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"

namespace orchard {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

const char* kKind = "orchardlab-frame-truth";

TrunkTruth readTrunk(const JsonFields& f) {
  TrunkTruth t;
  t.x = f.number("x");
  t.y = f.number("y");
  t.diameter = f.nonNegative("diameter");
  // Older annotations carry no "visible": every listed trunk was meant to be seen.
  t.visible = f.boolean("visible", true);
  return t;
}

AppleVisibility visibilityFromText(const JsonFields& f) {
  const std::string v = f.string("visibility", "unknown");
  if (v == "full") return AppleVisibility::Full;
  if (v == "partial") return AppleVisibility::Partial;
  if (v == "unknown") return AppleVisibility::Unknown;
  f.fail("visibility", "expected \"full\", \"partial\" or \"unknown\", got \"" + v + "\"");
}

const char* visibilityText(AppleVisibility v) {
  switch (v) {
    case AppleVisibility::Full: return "full";
    case AppleVisibility::Partial: return "partial";
    case AppleVisibility::Unknown: break;
  }
  return "unknown";
}

AppleTruth readApple(const JsonFields& f) {
  AppleTruth a;
  a.id = f.string("id", "");
  a.kind = f.string("kind", "");
  a.centre = f.vector3("centre");
  a.centreKnown = f.boolean("centre_known", true);
  a.diameter = f.nonNegative("diameter");
  a.visibility = visibilityFromText(f);
  if (f.has("box")) {
    const std::vector<double> b = f.numbers("box", 4);
    if (!(b[0] <= b[2] && b[1] <= b[3])) f.fail("box", "expected [u0, v0, u1, v1] with u0 <= u1, v0 <= v1");
    a.box = ImageBox{b[0], b[1], b[2], b[3]};
  }
  return a;
}

RejectedDetection readRejected(const JsonFields& f) {
  RejectedDetection r;
  r.object = f.string("object", "");
  if (r.object != "trunk" && r.object != "apple") f.fail("object", "expected \"trunk\" or \"apple\"");
  r.position = f.vector3("position");
  return r;
}

template <class T, class Read>
std::vector<T> readList(const JsonFields& root, const char* key, Read read) {
  std::vector<T> out;
  root.forEachObject(key, [&](const JsonFields& entry) { out.push_back(read(entry)); });
  return out;
}

void requireFinite(bool ok, const std::string& where, const std::string& origin) {
  if (!ok) throw IoError(origin, "not saved: " + where + " has a non-finite or negative value");
}

ordered_json vec3(const Eigen::Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

bool FrameTruth::operator==(const FrameTruth& o) const {
  if (frame != o.frame || source != o.source || exhaustive != o.exhaustive || trunks.size() != o.trunks.size() ||
      apples.size() != o.apples.size() || rejected.size() != o.rejected.size())
    return false;
  for (std::size_t i = 0; i < trunks.size(); ++i) {
    const TrunkTruth &a = trunks[i], &b = o.trunks[i];
    if (a.x != b.x || a.y != b.y || a.diameter != b.diameter || a.visible != b.visible) return false;
  }
  for (std::size_t i = 0; i < apples.size(); ++i) {
    const AppleTruth &a = apples[i], &b = o.apples[i];
    if (a.id != b.id || a.kind != b.kind || a.centre != b.centre || a.centreKnown != b.centreKnown ||
        a.diameter != b.diameter || a.visibility != b.visibility || a.box.has_value() != b.box.has_value())
      return false;
    if (a.box && (a.box->u0 != b.box->u0 || a.box->v0 != b.box->v0 || a.box->u1 != b.box->u1 ||
                  a.box->v1 != b.box->v1))
      return false;
  }
  for (std::size_t i = 0; i < rejected.size(); ++i)
    if (rejected[i].object != o.rejected[i].object || rejected[i].position != o.rejected[i].position)
      return false;
  return true;
}

FrameTruth frameTruthFromJson(const std::string& text, const std::string& origin) {
  const JsonFields root = JsonFields::parse(text, origin);
  const long long version = root.schemaVersion(kFrameTruthSchemaVersion, "an OrchardLab ground-truth file");

  FrameTruth truth;
  truth.source = root.string("source", "");
  if (version == 1) {
    // Schema 1: "frame" named the coordinate frame and had to be "ground".
    const std::string frame = root.string("frame", "ground");
    if (frame != "ground") root.fail("frame", "expected \"ground\", got \"" + frame + "\"");
    if (!root.has("trunks")) root.fail("trunks", "missing");
  } else {
    const std::string kind = root.string("kind", kKind);
    if (kind != kKind) root.fail("kind", "expected \"" + std::string(kKind) + "\", got \"" + kind + "\"");
    truth.frame = root.string("frame", "");
    truth.exhaustive = root.boolean("exhaustive", true);
  }
  truth.trunks = readList<TrunkTruth>(root, "trunks", readTrunk);
  truth.apples = readList<AppleTruth>(root, "apples", readApple);
  truth.rejected = readList<RejectedDetection>(root, "rejected", readRejected);
  return truth;
}

std::string frameTruthToJson(const FrameTruth& truth, const std::string& origin) {
  // ordered_json keeps the documented key order, so diffs of annotation files
  // stay readable; nlohmann writes doubles with round-trip precision.
  ordered_json root;
  root["schema_version"] = kFrameTruthSchemaVersion;
  root["kind"] = kKind;
  root["frame"] = truth.frame;
  root["source"] = truth.source;
  root["exhaustive"] = truth.exhaustive;
  auto trunks = ordered_json::array();
  for (std::size_t i = 0; i < truth.trunks.size(); ++i) {
    const TrunkTruth& t = truth.trunks[i];
    // Refuse what the loader would reject (nlohmann writes NaN as null): a
    // saved annotation must always load back.
    requireFinite(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.diameter) && t.diameter >= 0,
                  "trunks[" + std::to_string(i) + "]", origin);
    trunks.push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}, {"visible", t.visible}});
  }
  root["trunks"] = std::move(trunks);
  auto apples = ordered_json::array();
  for (std::size_t i = 0; i < truth.apples.size(); ++i) {
    const AppleTruth& a = truth.apples[i];
    const bool boxOk = !a.box || (std::isfinite(a.box->u0) && std::isfinite(a.box->v0) &&
                                  std::isfinite(a.box->u1) && std::isfinite(a.box->v1));
    requireFinite(finite3(a.centre) && std::isfinite(a.diameter) && a.diameter >= 0 && boxOk,
                  "apples[" + std::to_string(i) + "]", origin);
    ordered_json e;
    e["id"] = a.id;
    e["kind"] = a.kind;
    e["centre"] = vec3(a.centre);
    e["centre_known"] = a.centreKnown;
    e["diameter"] = a.diameter;
    e["visibility"] = visibilityText(a.visibility);
    if (a.box) e["box"] = ordered_json::array({a.box->u0, a.box->v0, a.box->u1, a.box->v1});
    apples.push_back(std::move(e));
  }
  root["apples"] = std::move(apples);
  auto rejected = ordered_json::array();
  for (std::size_t i = 0; i < truth.rejected.size(); ++i) {
    const RejectedDetection& r = truth.rejected[i];
    requireFinite(finite3(r.position), "rejected[" + std::to_string(i) + "]", origin);
    rejected.push_back({{"object", r.object}, {"position", vec3(r.position)}});
  }
  root["rejected"] = std::move(rejected);
  return root.dump(2) + "\n";
}

FrameTruth loadFrameTruth(const std::string& path) { return frameTruthFromJson(readFile(path), path); }

void saveFrameTruth(const FrameTruth& truth, const std::string& path) {
  writeFileAtomically(path, frameTruthToJson(truth, path));
}

std::string frameTruthCsv(const FrameTruth& truth) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "object,x,y,z,diameter,visible,visibility,id,kind,u0,v0,u1,v1\n";
  for (const TrunkTruth& t : truth.trunks)
    csv << "trunk," << t.x << "," << t.y << ",," << t.diameter << "," << (t.visible ? "true" : "false") << ",,,,,,,\n";
  for (const AppleTruth& a : truth.apples) {
    csv << "apple," << a.centre.x() << "," << a.centre.y() << "," << a.centre.z() << "," << a.diameter << ","
        << (a.visibility != AppleVisibility::Unknown ? "true" : "") << "," << visibilityText(a.visibility) << ",\""
        << a.id << "\",\"" << a.kind << "\",";
    if (a.box) csv << a.box->u0 << "," << a.box->v0 << "," << a.box->u1 << "," << a.box->v1;
    else csv << ",,,";
    csv << "\n";
  }
  for (const RejectedDetection& r : truth.rejected)
    csv << "rejected-" << r.object << "," << r.position.x() << "," << r.position.y() << "," << r.position.z()
        << ",,,,,,,,,\n";
  return csv.str();
}

std::string sidecarPathFor(const std::string& framePath) {
  const std::filesystem::path p(framePath);
  return (p.parent_path() / (p.stem().string() + ".truth.json")).string();
}

}  // namespace orchard
