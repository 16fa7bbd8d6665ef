#include "apples/grap_truth.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/image_file.h"

namespace orchard::apples {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, sep)) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

double number(const std::string& text, const std::string& path, int line, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    throw IoError(path, "line " + std::to_string(line) + ": " + what + " '" + text + "' is not a number");
  }
}

struct Measure {
  double diameterM = 0;
  AppleVisibility visibility = AppleVisibility::Unknown;
};

void readMeasures(const std::string& path, std::map<std::string, Measure>& out) {
  std::istringstream in(readFile(path));
  std::string line;
  if (!std::getline(in, line)) throw IoError(path, "empty measures file");
  const auto header = split(line, ';');
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int id = column("fruit_id"), cal = column("lab.o_caliber_mm"), occ = column("lab.occluded");
  if (id < 0 || cal < 0) throw IoError(path, "missing column fruit_id or lab.o_caliber_mm");
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    const auto cells = split(line, ';');
    if (static_cast<int>(cells.size()) <= std::max(id, cal)) throw IoError(path, "line " + std::to_string(lineNo) + ": too few columns");
    Measure m;
    m.diameterM = number(cells[static_cast<std::size_t>(cal)], path, lineNo, "lab.o_caliber_mm") / 1000.0;
    if (occ >= 0 && static_cast<int>(cells.size()) > occ) {
      const std::string& o = cells[static_cast<std::size_t>(occ)];
      m.visibility = o == "YES" ? AppleVisibility::Partial : o == "NO" ? AppleVisibility::Full : AppleVisibility::Unknown;
    }
    out[cells[static_cast<std::size_t>(id)]] = m;
  }
}

std::map<int, std::string> readLabelmap(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_array()) throw IoError(path, "labelmap must be a JSON array");
  std::map<int, std::string> out;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("object_id") || !e.contains("object_name") || !e["object_id"].is_number_integer() ||
        !e["object_name"].is_string())
      throw IoError(path, "every labelmap entry needs an integer object_id and a string object_name");
    out[e["object_id"].get<int>()] = e["object_name"].get<std::string>();
  }
  return out;
}

// Median depth (m) of the valid pixels in the box (restricted to the mask when given).
double medianDepth(const RgbdFrame& f, const cv::Mat& mask, const ImageBox& b) {
  std::vector<std::uint16_t> d;
  const int u0 = std::max(0, static_cast<int>(b.u0)), u1 = std::min(f.depth.cols - 1, static_cast<int>(b.u1));
  const int v0 = std::max(0, static_cast<int>(b.v0)), v1 = std::min(f.depth.rows - 1, static_cast<int>(b.v1));
  for (int pass = 0; pass < 2 && d.empty(); ++pass)  // a box whose mask has no depth falls back to the box
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const std::uint16_t z = f.depth.at<std::uint16_t>(v, u);
        if (z && (pass == 1 || mask.empty() || mask.at<std::uint8_t>(v, u))) d.push_back(z);
      }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2] * f.intrinsics.depthUnitM;
}

}  // namespace

GrapTruthFiles findGrapTruthFiles(const std::string& colorFramePath) {
  const fs::path p(colorFramePath);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string stem = p.stem().string();
  GrapTruthFiles f;
  auto ifExists = [](const fs::path& c) { return fs::is_regular_file(c) ? c.string() : std::string(); };
  f.annotations = ifExists(dir / (stem + "_annotations.csv"));
  f.mask = ifExists(dir / (stem + "_mask.png"));
  f.labelmap = ifExists(dir / "labelmap_apples_id.json");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".csv" &&
        (name.rfind("fruit_measures", 0) == 0 || name.rfind("CALIBRATION_SPHERES", 0) == 0))
      f.measures.push_back(e.path().string());
  }
  std::sort(f.measures.begin(), f.measures.end());
  return f;
}

AppleTruthList loadGrapTruth(const GrapTruthFiles& files, const RgbdFrame* frame) {
  if (files.annotations.empty()) throw IoError("GRAP ground truth", "no annotations CSV (STEM_C_annotations.csv)");
  if (files.labelmap.empty()) throw IoError(files.annotations, "no labelmap_apples_id.json beside it");
  if (files.measures.empty()) throw IoError(files.annotations, "no fruit_measures*.csv beside it");
  const auto labels = readLabelmap(files.labelmap);
  std::map<std::string, Measure> measures;
  for (const auto& m : files.measures) readMeasures(m, measures);
  cv::Mat mask;
  if (!files.mask.empty() && frame) {
    mask = readImageFile(files.mask, cv::IMREAD_GRAYSCALE);
    if (mask.empty()) throw IoError(files.mask, "cannot decode mask image");
    if (mask.size() != frame->depth.size()) throw IoError(files.mask, "mask size differs from the frame's");
  }
  AppleTruthList out;
  std::istringstream in(readFile(files.annotations));
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    const auto c = split(line, ',');
    if (c.size() < 6) throw IoError(files.annotations, "line " + std::to_string(lineNo) + ": expected 6 columns");
    const double x = number(c[1], files.annotations, lineNo, "x"), y = number(c[2], files.annotations, lineNo, "y");
    const double w = number(c[3], files.annotations, lineNo, "width"), h = number(c[4], files.annotations, lineNo, "height");
    const int objectId = static_cast<int>(number(c[5], files.annotations, lineNo, "object_id"));
    if (w <= 0 || h <= 0) throw IoError(files.annotations, "line " + std::to_string(lineNo) + ": empty box");
    const auto label = labels.find(objectId);
    if (label == labels.end())
      throw IoError(files.annotations, "line " + std::to_string(lineNo) + ": object_id " + std::to_string(objectId) +
                                           " is not in " + files.labelmap);
    AppleTruth t;
    t.id = label->second;
    t.kind = t.id.rfind("BALL", 0) == 0 ? "ball" : "red";
    t.box = ImageBox{x, y, x + w, y + h};
    t.centreKnown = false;
    const auto m = measures.find(t.id);
    if (m != measures.end()) {
      t.diameter = m->second.diameterM;
      t.visibility = m->second.visibility;
    }
    if (frame) {
      const double z = medianDepth(*frame, mask, *t.box);
      if (z > 0) {
        const Eigen::Vector3f c3 = frame->intrinsics.unproject(0.5 * (t.box->u0 + t.box->u1), 0.5 * (t.box->v0 + t.box->v1),
                                                               z + 0.5 * t.diameter);
        t.centre = c3.cast<double>();
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace orchard::apples
