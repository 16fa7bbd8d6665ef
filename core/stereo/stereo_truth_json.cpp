#include "stereo/stereo_truth_json.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "framework/errors.h"
#include "framework/image_file.h"
#include "framework/json_fields.h"

namespace fs = std::filesystem;

namespace orchard::stereo {
namespace {

const char* kKey = "stereo";

std::string fileOf(const StereoMaskTruth& t, bool left, const std::string& sidecar) {
  const std::string& named = left ? t.leftFile : t.rightFile;
  return named.empty() ? fs::path(defaultMaskFile(sidecar, left)).filename().string() : named;
}

}  // namespace

std::string defaultMaskFile(const std::string& sidecarPath, bool left) {
  std::string name = fs::path(sidecarPath).filename().string();
  const std::string tail = ".truth.json";
  if (name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0)
    name.resize(name.size() - tail.size());
  else
    name = fs::path(name).stem().string();
  return (fs::path(sidecarPath).parent_path() / (name + (left ? ".left-mask.png" : ".right-mask.png"))).string();
}

void readStereoTruth(const JsonFields& root, FrameTruth& truth) {
  if (!root.has(kKey)) return;
  const JsonFields s = root.object(kKey, true);
  const fs::path dir = fs::path(root.origin()).parent_path();
  const auto mask = [&](const char* key, std::string& file, cv::Mat& out) {
    if (!s.has(key)) return;
    file = s.requiredString(key);
    const std::string path = (dir / file).string();
    // The default name is re-derived wherever the truth is saved next (an
    // autosave's masks, restored, are committed under the sidecar's names).
    if (file == fs::path(defaultMaskFile(root.origin(), std::string(key) == "left_mask")).filename().string())
      file.clear();
    try {
      out = readImageFile(path, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      out.release();
    }
    if (out.empty()) throw IoError(path, "the trunk mask named by " + root.origin() + " cannot be read");
    out = out > 127;
  };
  mask("left_mask", truth.stereo.leftFile, truth.stereo.left);
  mask("right_mask", truth.stereo.rightFile, truth.stereo.right);
  if (s.has("left_disparity")) truth.stereo.leftDisparity = s.nonNegative("left_disparity");
  if (s.has("right_disparity")) truth.stereo.rightDisparity = s.nonNegative("right_disparity");
}

void writeStereoTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) {
  const StereoMaskTruth& t = truth.stereo;
  if (t.empty()) return;
  nlohmann::ordered_json s;
  if (!t.left.empty()) s["left_mask"] = fileOf(t, true, origin);
  if (!t.right.empty()) s["right_mask"] = fileOf(t, false, origin);
  for (const auto& [key, value] : {std::pair{"left_disparity", t.leftDisparity}, {"right_disparity", t.rightDisparity}})
    if (value) {
      requireSavable(std::isfinite(*value) && *value >= 0, std::string(kKey) + "." + key, origin);
      s[key] = *value;
    }
  root[kKey] = std::move(s);
}

void saveStereoMasks(const FrameTruth& truth, const std::string& sidecarPath) {
  const fs::path dir = fs::path(sidecarPath).parent_path();
  for (bool left : {true, false}) {
    const cv::Mat& m = left ? truth.stereo.left : truth.stereo.right;
    if (m.empty()) continue;
    const std::string path = (dir / fileOf(truth.stereo, left, sidecarPath)).string();
    writePngAtomically(path, m);
  }
}

}  // namespace orchard::stereo
