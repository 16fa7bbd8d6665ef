// The naming rules of stereo frames (stereo_files.h).
#include "stereo/stereo_files.h"
#include "io/bag/bag_frames.h"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "framework/errors.h"

namespace fs = std::filesystem;

namespace orchard::stereo {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
bool isImage(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".bmp" ||
         ext == ".ppm" || ext == ".pgm";
}
std::string existing(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : std::string();
}
std::string firstExisting(std::initializer_list<fs::path> paths) {
  for (const fs::path& p : paths)
    if (std::string s = existing(p); !s.empty()) return s;
  return {};
}
// The first file of `dir` whose lower-case name ends with `tail`.
std::string firstEndingWith(const fs::path& dir, const std::string& tail) {
  std::error_code ec;
  std::vector<std::string> hits;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && endsWith(lower(e.path().filename().string()), tail)) hits.push_back(e.path().string());
  std::sort(hits.begin(), hits.end());
  return hits.empty() ? std::string() : hits.front();
}

const std::regex& kittiName() {
  static const std::regex r("[0-9]+_[0-9]+");
  return r;
}
bool kittiFirst(const fs::path& p) {
  const std::string dir = p.parent_path().filename().string();
  return (dir == "image_0" || dir == "image_2") && std::regex_match(p.stem().string(), kittiName());
}

// "left" -> "right" keeping the case style; the last occurrence.
std::string leftToRight(const std::string& s) {
  const std::string l = lower(s);
  const std::size_t at = l.rfind("left");
  if (at == std::string::npos) return {};
  std::string word = s.substr(at, 4), repl = "right";
  if (word == "Left") repl = "Right";
  if (word == "LEFT") repl = "RIGHT";
  return s.substr(0, at) + repl + s.substr(at + 4);
}

}  // namespace

std::optional<StereoLayout> firstImageLayout(const std::string& path) {
  if (!isImage(path)) return std::nullopt;
  const fs::path p(path);
  const std::string stem = lower(p.stem().string());
  if (kittiFirst(p)) return StereoLayout::Kitti;
  if (endsWith(stem, "_ref")) return StereoLayout::Iscc;
  if (stem == "im2" || endsWith(stem, "_image_02")) return StereoLayout::Middlebury2003;
  if (stem == "im0") return StereoLayout::Middlebury2014;
  // Masks and disparity maps of a left image are not frames.
  for (const char* tail : {"_mask", "_disp", "_gt", "_truth"})
    if (endsWith(stem, tail)) return std::nullopt;
  if (stem.find("disp") != std::string::npos) return std::nullopt;
  if (!leftToRight(p.stem().string()).empty()) return StereoLayout::LeftRight;
  if (lower(p.parent_path().filename().string()) == "left") return StereoLayout::LeftRight;
  return std::nullopt;
}

std::string partnerOf(const std::string& first, StereoLayout layout) {
  const fs::path p(first);
  const std::string stem = p.stem().string(), ext = p.extension().string();
  const fs::path dir = p.parent_path();
  switch (layout) {
    case StereoLayout::Iscc: return (dir / (stem.substr(0, stem.size() - 4) + "_tar" + ext)).string();
    case StereoLayout::Middlebury2003:
      if (lower(stem) == "im2") return (dir / ("im6" + ext)).string();
      return (dir / (stem.substr(0, stem.size() - 2) + "06" + ext)).string();
    case StereoLayout::Middlebury2014: return (dir / ("im1" + ext)).string();
    case StereoLayout::Kitti: {
      const std::string d = dir.filename().string() == "image_0" ? "image_1" : "image_3";
      return (dir.parent_path() / d / p.filename()).string();
    }
    case StereoLayout::LeftRight:
      if (std::string r = leftToRight(stem); !r.empty()) return (dir / (r + ext)).string();
      return (dir.parent_path() / "right" / p.filename()).string();
  }
  return {};
}

namespace {

void findTruth(StereoFiles& f) {
  const fs::path left(f.left), right(f.right);
  const fs::path dir = left.parent_path();
  const std::string ls = left.stem().string(), rs = right.stem().string();
  switch (f.layout) {
    case StereoLayout::Iscc:
      f.leftMask = existing(dir / (ls + "_r_b.png"));
      f.rightMask = existing(right.parent_path() / (rs + "_r_b.png"));
      f.leftCutout = existing(dir / (ls + "_r.png"));
      f.rightCutout = existing(right.parent_path() / (rs + "_r.png"));
      f.leftDisparity = existing(dir / "disparity_maps" / (ls + "_d.png"));
      f.rightDisparity = existing(right.parent_path() / "disparity_maps" / (rs + "_d.png"));
      break;
    case StereoLayout::Middlebury2003: {
      f.disparityScale8 = 4;  // Middlebury 2003 stores disparity x 4
      const bool short_ = lower(ls) == "im2";
      const std::string prefix = short_ ? "" : ls.substr(0, ls.size() - std::string("image_02").size());
      f.leftDisparity = short_ ? existing(dir / "disp2.png") : existing(dir / (prefix + "disp_02.png"));
      f.rightDisparity = short_ ? existing(dir / "disp6.png") : existing(dir / (prefix + "disp_06.png"));
      if (f.rightDisparity.empty()) f.rightDisparity = firstEndingWith(dir, "disp_right.tif");
      f.leftNonOccluded = existing(dir / "nonocc.png");
      if (f.leftNonOccluded.empty()) f.leftNonOccluded = firstEndingWith(dir, "occlusion_left.png");
      break;
    }
    case StereoLayout::Middlebury2014:
      f.leftDisparity = firstExisting({dir / "disp0GT.pfm", dir / "disp0.pfm"});
      f.rightDisparity = firstExisting({dir / "disp1GT.pfm", dir / "disp1.pfm"});
      f.leftNonOccluded = existing(dir / "mask0nocc.png");
      break;
    case StereoLayout::Kitti: {
      const fs::path root = dir.parent_path(), name = left.filename();
      f.leftDisparity = firstExisting({root / "disp_noc_0" / name, root / "disp_noc" / name});
      f.leftAllDisparity = firstExisting({root / "disp_occ_0" / name, root / "disp_occ" / name});
      break;
    }
    case StereoLayout::LeftRight:
      f.leftMask = existing(dir / (ls + "_mask.png"));
      f.rightMask = existing(right.parent_path() / (rs + "_mask.png"));
      f.leftDisparity = firstExisting({dir / (ls + "_disp.pfm"), dir / (ls + "_disp.png")});
      f.rightDisparity = firstExisting({right.parent_path() / (rs + "_disp.pfm"), right.parent_path() / (rs + "_disp.png")});
      break;
  }
}

std::string findCalibration(const StereoFiles& f) {
  const fs::path left(f.left), dir = left.parent_path();
  if (f.layout == StereoLayout::Kitti) {
    const std::string frame = left.stem().string().substr(0, left.stem().string().find('_'));
    return firstExisting({dir.parent_path() / "calib" / (frame + ".txt"),
                          dir.parent_path() / "calib_cam_to_cam" / (frame + ".txt")});
  }
  return firstExisting({dir / "calib.txt", dir / "calib.yaml", dir / "calib.yml", dir / "calib.xml",
                        dir / "stereo.yaml", dir / "stereo.yml", dir / "stereo.xml"});
}

}  // namespace

StereoFiles findStereoFiles(const std::string& first, const std::string& right, const std::string& calibration) {
  StereoFiles f;
  f.left = first;
  std::error_code ec;
  if (bag::isBagFrameRef(first)) {  // a recording's left and right messages, paired by stamp
    f.right = right.empty() ? bag::pairedRef(first) : right;
    if (f.right.empty()) throw IoError(first, "a single image of a bag; a stereo frame needs --right-topic");
    // No --calib: the two CameraInfos recorded beside the images, when there are.
    f.calibration = !calibration.empty() ? calibration : bag::hasCameraInfo(first) ? first : "";
    return f;
  }
  if (!fs::is_regular_file(first, ec)) throw IoError(first, "no such image");
  const std::optional<StereoLayout> layout = firstImageLayout(first);
  if (!layout && right.empty())
    throw IoError(first, "not the first image of a stereo pair by any naming rule (X_ref, ...left..., im2, "
                         "X_image_02, im0, image_2/N_10); name its partner");
  f.layout = layout.value_or(StereoLayout::LeftRight);
  f.right = right.empty() ? partnerOf(first, f.layout) : right;
  if (!fs::is_regular_file(f.right, ec))
    throw IoError(f.right, right.empty() ? "the partner image of " + first + " (by its naming rule) does not exist"
                                         : "no such image");
  f.calibration = calibration.empty() ? findCalibration(f) : calibration;
  findTruth(f);
  return f;
}

}  // namespace orchard::stereo
