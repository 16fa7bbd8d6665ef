#pragma once
// CloudView's private parts, shared by its translation units (drawing in
// cloud_view.cpp, picking in cloud_view_picking.cpp), so that VTK and PCL
// stay out of cloud_view.h.
#include <QLabel>
#include <QStackedLayout>
#include <algorithm>
#include <cmath>
#include <string>

#include <vtkProp.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "common/cloud_view.h"
#include "common/vtk_gl_widget.h"

// Only cloud_view.cpp, which creates and destroys it, needs the whole
// visualizer: PCL's headers are slow to compile.
namespace pcl::visualization {
class PCLVisualizer;
}

namespace orchard::gui::cloud_view_detail {

// Detections carry a diameter but no height; a cylinder up to a typical
// first fork reads as a trunk without hiding the canopy points above it.
constexpr double kTrunkHeight = 1.2;
constexpr double kMarkerHeight = kTrunkHeight + 0.25;
constexpr double kPickSlackPx = 6;

// Drawn a little wider than the estimated trunk: a cylinder of the trunk's own
// size sits inside the trunk's points and is hidden by them.
inline double drawnRadius(const CylinderMark& det) { return std::max(det.diameter / 2, 0.03) + 0.05; }
inline const std::string kCloudId = "cloud";

inline std::string detectionId(int i) { return "detection_" + std::to_string(i); }
inline std::string truthId(int i) { return "truth_" + std::to_string(i); }
inline std::string truthStemId(int i) { return "truth_stem_" + std::to_string(i); }
inline std::string sphereId(int i) { return "sphere_" + std::to_string(i); }

inline std::uint32_t packRgb(int r, int g, int b) {
  return (static_cast<std::uint32_t>(r) << 16) | (static_cast<std::uint32_t>(g) << 8) | static_cast<std::uint32_t>(b);
}

// A perceptually ordered ramp (dark blue, cyan, green, yellow, red) so that
// height steps of a few centimetres near the ground stay visible.
inline std::uint32_t rampColor(float t) {
  static const float stops[5][3] = {{30, 60, 170}, {40, 180, 220}, {90, 200, 80}, {240, 220, 60}, {220, 60, 40}};
  t = std::clamp(t, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(3, static_cast<int>(t));
  const float f = t - static_cast<float>(i);
  const auto mix = [&](int c) { return static_cast<int>(stops[i][c] + f * (stops[i + 1][c] - stops[i][c])); };
  return packRgb(mix(0), mix(1), mix(2));
}

}  // namespace orchard::gui::cloud_view_detail

namespace orchard::gui {

using namespace cloud_view_detail;

struct CloudView::Impl {
  QStackedLayout* stack = nullptr;
  QLabel* placeholder = nullptr;
  QString placeholderWhy;
  VtkGlWidget* gl = nullptr;  // null where the platform has no OpenGL
  vtkSmartPointer<vtkRenderer> renderer;
  std::unique_ptr<pcl::visualization::PCLVisualizer> viz;
  bool cloudAdded = false;
  // During a paint's layer passes: every prop and whether it was visible.
  std::vector<std::pair<vtkProp*, bool>> shownProps;

  // The drawn data, kept so colour modes and presets need no new frame.
  std::vector<Eigen::Vector3f> points;  // finite points, ground frame
  std::vector<std::uint8_t> isGround;   // per point: in XYZ_P
  std::vector<std::uint32_t> rgb;       // per point, when the cloud has colour
  Eigen::Vector3f sensor = Eigen::Vector3f::Zero();  // sensor origin, ground frame
  std::vector<CylinderMark> detections;
  int shownDetections = 0;
  FrameTruth truth;
  int shownTruth = 0;
  std::vector<std::uint32_t> source;  // per drawn point: its index in the cloud given to setCloud
  std::size_t inputSize = 0;          // points of that cloud, finite or not
  std::vector<std::uint32_t> custom;  // setPointColors, per drawn point; empty: the colour mode
  Eigen::Isometry3f fromInput = Eigen::Isometry3f::Identity();
  std::vector<CloudView::SphereMark> spheres;
  int shownSpheres = 0;

  ColorMode mode = ColorMode::Height;
  double pointSize = 2;
  int highlight = -1;
  bool cameraPlaced = false;

  std::vector<std::uint32_t> colors() const {
    if (!custom.empty() && custom.size() == points.size()) return custom;
    std::vector<std::uint32_t> out(points.size());
    if (mode == ColorMode::Rgb && rgb.size() == points.size()) return rgb;
    if (mode == ColorMode::Stage) {
      for (std::size_t i = 0; i < points.size(); ++i)
        out[i] = isGround[i] ? packRgb(205, 150, 80) : packRgb(120, 135, 155);
      return out;
    }
    // Height: the 2nd..98th percentile range, so a few flying pixels or a
    // tall canopy do not flatten the colours of everything else.
    if (points.empty()) return out;
    std::vector<float> z;
    const std::size_t step = std::max<std::size_t>(1, points.size() / 20000);
    for (std::size_t i = 0; i < points.size(); i += step) z.push_back(points[i].z());
    const auto at = [&z](double q) {
      auto it = z.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(z.size() - 1));
      std::nth_element(z.begin(), it, z.end());
      return *it;
    };
    const float lo = at(0.02);
    const float hi = std::max(at(0.98), lo + 0.5f);
    for (std::size_t i = 0; i < points.size(); ++i) out[i] = rampColor((points[i].z() - lo) / (hi - lo));
    return out;
  }

  void detectionColor(int i, double rgbOut[3]) const {
    const bool accepted = detections[static_cast<std::size_t>(i)].accepted;
    const double hl[3] = {1.0, 0.85, 0.1}, ok[3] = {0.2, 0.85, 0.3}, no[3] = {0.9, 0.2, 0.2};
    const double* c = i == highlight ? hl : accepted ? ok : no;
    std::copy(c, c + 3, rgbOut);
  }
};

}  // namespace orchard::gui
