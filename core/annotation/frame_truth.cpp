#include "annotation/frame_truth.h"
#include "io/bag/bag_frames.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framework/json_fields.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "registry/pipelines.h"

namespace orchard {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

const char* kKind = "orchardlab-frame-truth";

RejectedDetection readRejected(const JsonFields& f) {
  RejectedDetection r;
  r.object = f.string("object", "");
  if (r.object != "trunk" && r.object != "apple") f.fail("object", "expected \"trunk\" or \"apple\"");
  r.position = f.vector3("position");
  return r;
}

// The simple form the README documents for hand-written truth: no
// schema_version and no kind, just a pipeline's object list (its key and
// fields are the pipeline's own, read by its readTruth). It reads as the current schema with every
// optional field at its default, and is saved back in the full form.
bool isSimpleForm(const JsonFields& root) {
  if (root.has("schema_version") || root.has("kind")) return false;
  for (const auto& [key, value] : root.raw().items())
    if (value.is_array()) return true;
  return false;
}

template <class T, class Read>
std::vector<T> readList(const JsonFields& root, const char* key, Read read) {
  std::vector<T> out;
  root.forEachObject(key, [&](const JsonFields& entry) { out.push_back(read(entry)); });
  return out;
}

}  // namespace

const char* visibilityText(AppleVisibility v) {
  switch (v) {
    case AppleVisibility::Full: return "full";
    case AppleVisibility::Partial: return "partial";
    case AppleVisibility::Unknown: break;
  }
  return "unknown";
}

std::optional<AppleVisibility> visibilityFromText(const std::string& v) {
  if (v == "full") return AppleVisibility::Full;
  if (v == "partial") return AppleVisibility::Partial;
  if (v == "unknown") return AppleVisibility::Unknown;
  return std::nullopt;
}

void requireSavable(bool ok, const std::string& where, const std::string& origin) {
  if (!ok) throw IoError(origin, "not saved: " + where + " has a non-finite or negative value");
}

double roundedForJson(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(value * scale) / scale;
  // Far beyond any scene (or a scale overflow): keep the value itself.
  if (!std::isfinite(r) || std::abs(value) > 1e12) return value;
  return r == 0 ? 0.0 : r;  // no "-0.0"
}

void roundVector3(Eigen::Vector3d& v, int decimals) {
  for (int i = 0; i < 3; ++i) v[i] = roundedForJson(v[i], decimals);
}

FrameTruth sidecarForm(FrameTruth truth) {
  for (const PipelineInterface* p : pipelines()) p->roundTruth(truth);
  for (RejectedDetection& r : truth.rejected) roundVector3(r.position, kMetreDecimals);
  return truth;
}

nlohmann::ordered_json jsonVector3(const Eigen::Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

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
  if (!(stereo == o.stereo) || !(convexFruit == o.convexFruit)) return false;
  for (std::size_t i = 0; i < rejected.size(); ++i)
    if (rejected[i].object != o.rejected[i].object || rejected[i].position != o.rejected[i].position)
      return false;
  return true;
}

FrameTruth frameTruthFromJson(const std::string& text, const std::string& origin) {
  const JsonFields root = JsonFields::parse(text, origin);
  const long long version = isSimpleForm(root) ? kFrameTruthSchemaVersion
                                               : root.schemaVersion(kFrameTruthSchemaVersion, "an OrchardLab ground-truth file");

  FrameTruth truth;
  truth.source = root.string("source", "");
  if (version == 1) {
    // Schema 1: "frame" named the coordinate frame and had to be "ground".
    const std::string frame = root.string("frame", "ground");
    if (frame != "ground") root.fail("frame", "expected \"ground\", got \"" + frame + "\"");
  } else {
    const std::string kind = root.string("kind", kKind);
    if (kind != kKind) root.fail("kind", "expected \"" + std::string(kKind) + "\", got \"" + kind + "\"");
    truth.frame = root.string("frame", "");
    truth.exhaustive = root.boolean("exhaustive", true);
  }
  // Each pipeline reads the objects it owns, in registry order.
  for (const PipelineInterface* p : pipelines()) p->readTruth(root, version, truth);
  truth.rejected = readList<RejectedDetection>(root, "rejected", readRejected);
  return truth;
}

std::string frameTruthToJson(const FrameTruth& exact, const std::string& origin) {
  const FrameTruth truth = sidecarForm(exact);
  // ordered_json keeps the documented key order, so diffs of annotation files
  // stay readable; nlohmann writes doubles with round-trip precision.
  ordered_json root;
  root["schema_version"] = kFrameTruthSchemaVersion;
  root["kind"] = kKind;
  root["frame"] = truth.frame;
  root["source"] = truth.source;
  root["exhaustive"] = truth.exhaustive;
  for (const PipelineInterface* p : pipelines()) p->writeTruth(truth, root, origin);
  auto rejected = ordered_json::array();
  for (std::size_t i = 0; i < truth.rejected.size(); ++i) {
    const RejectedDetection& r = truth.rejected[i];
    requireSavable(r.position.allFinite(), "rejected[" + std::to_string(i) + "]", origin);
    rejected.push_back({{"object", r.object}, {"position", jsonVector3(r.position)}});
  }
  root["rejected"] = std::move(rejected);
  return root.dump(2) + "\n";
}

FrameTruth loadFrameTruth(const std::string& path) { return frameTruthFromJson(readFile(path), path); }

void saveFrameTruth(const FrameTruth& truth, const std::string& path) {
  const std::string json = frameTruthToJson(truth, path);  // refuses bad values before any file is written
  // A bag frame's sidecar lives in a folder of the bag's (made on first save).
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::exists(parent, ec) && parent.parent_path().extension() == ".truth")
    std::filesystem::create_directories(parent, ec);
  for (const PipelineInterface* p : pipelines()) p->saveTruthFiles(truth, path);
  writeFileAtomically(path, json);
}

void removeFrameTruth(const std::string& path) {
  std::error_code ignored;
  for (const PipelineInterface* p : pipelines())
    for (const std::string& file : p->truthFilesNamedAfter(path)) std::filesystem::remove(file, ignored);
  std::filesystem::remove(path, ignored);
}

bool StereoMaskTruth::operator==(const StereoMaskTruth& o) const {
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    if (a.empty() || b.empty()) return a.empty() == b.empty();
    return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
  };
  return same(left, o.left) && same(right, o.right) && leftFile == o.leftFile && rightFile == o.rightFile &&
         leftDisparity == o.leftDisparity && rightDisparity == o.rightDisparity;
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
  if (const auto ref = bag::parseBagFrameRef(framePath)) return bag::bagFrameSidecar(*ref);
  const std::filesystem::path p(framePath);
  return (p.parent_path() / (p.stem().string() + ".truth.json")).string();
}

}  // namespace orchard
