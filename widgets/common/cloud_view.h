#pragma once
// The 3D view of one frame: the point cloud in the ground frame, the trunk
// detections as cylinders and the ground-truth trunks as markers.
//
// Drawing goes through PCL's visualizer on the render window of a VtkGlWidget
// (our Qt6 host for VTK). Where no OpenGL context can exist (the offscreen
// platform, a display without GLX) the view shows a placeholder with the
// frame's counts instead, and every setter still works. PCL and VTK types
// stay in cloud_view.cpp.
#include <QColor>
#include <QImage>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "annotation/frame_truth.h"
#include <Eigen/Geometry>

#include "framework/cloud.h"
#include <Eigen/Geometry>

#include "framework/cloud.h"

namespace orchard::gui {

// A detection drawn as a vertical cylinder standing on the ground (ground
// frame, m): accepted green, rejected red, the highlighted one yellow.
struct CylinderMark {
  double x = 0, y = 0;
  double diameter = 0;
  bool accepted = true;
};

class CloudView : public QWidget {
  Q_OBJECT
 public:
  enum class ColorMode {
    Height,  // height above the ground plane, blue (low) to red (high)
    Stage,   // XYZ_P (ground points within T_p, stage 3) vs the rest
    Rgb,     // the cloud's own colours; height when the cloud has none
  };
  enum class CameraPreset {
    Top,     // from above, sensor heading up
    Side,    // from the sensor's right, level
    Sensor,  // from the sensor, looking along its heading
  };

  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  // A cloud on its own. groundFromInput places it in the ground frame;
  // groundIndices (indices into cloud) are the points coloured as ground.
  void setCloud(const PointCloud& cloud,
                const Eigen::Isometry3f& groundFromInput = Eigen::Isometry3f::Identity(),
                const std::vector<std::uint32_t>& groundIndices = {});
  void setDetections(const std::vector<CylinderMark>& detections);
  void setGroundTruth(const FrameTruth& truth);
  void clear();
  // A new frame opens: its first cloud is fitted (the sensor's view), unless
  // the user asked to keep the view between frames (common/view_policy.h).
  // Re-runs of one frame never move the camera.
  void beginFrame();

  // Generic drawing for pipelines other than trunks (the apple workbench).
  // Per-point colours (0xRRGGBB), one per point of the cloud last given to
  // setCloud, in its order; they replace the colour mode until cleared (an
  // empty list) or a new cloud is set. A list of another length is ignored.
  void setPointColors(const std::vector<std::uint32_t>& colors);
  bool hasPointColors() const;
  struct SphereMark {
    Eigen::Vector3d centre{0, 0, 0};  // the cloud's own frame (setCloud's groundFromInput is applied)
    double radius = 0;
    QColor color = Qt::green;
    bool wireframe = false;  // e.g. ground truth around a solid detection
    double opacity = 1;      // < 1: the points inside show through
  };
  // Replaces the spheres drawn.
  void setSpheres(const std::vector<SphereMark>& spheres);
  std::size_t sphereCount() const;

  void setColorMode(ColorMode mode);
  ColorMode colorMode() const;
  bool cloudHasRgb() const;
  void setPointSize(double pixels);
  double pointSize() const;
  void setCameraPreset(CameraPreset preset);

  // Linked selection: draws detection `index` highlighted (-1: none). Does not
  // emit detectionPicked.
  void highlight(int detectionIndex);
  int highlighted() const;
  // The detection drawn nearest to `pos` (widget pixels), -1 if none is
  // within a few pixels of its cylinder or there is no 3D view.
  int detectionAt(QPoint pos) const;
  // The drawn point under `pos` (ground frame), else the point where the
  // view ray meets the ground plane; none without a 3D view.
  std::optional<Eigen::Vector3d> pointAt(QPoint pos) const;

  // The view as shown (3D rendering or placeholder). Show the view first: a
  // GL widget that has never been shown has nothing to grab.
  QImage grabImage();
  // True when the placeholder stands in for the 3D view.
  bool isPlaceholder() const;
  QString placeholderText() const;

  std::size_t pointCount() const;  // finite points drawn
  int cloudsSet() const { return cloudsSet_; }  // setCloud calls: each transforms and uploads every point
  const std::vector<CylinderMark>& detections() const;

 signals:
  // The user clicked near detection `index` (it is highlighted already).
  void detectionPicked(int index);
  // Shift+click: the user asks for a ground-truth trunk at (x, y), ground frame.
  void annotateAt(double x, double y);

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
  int cloudsSet_ = 0;

  void showPlaceholder(const QString& why);
  void showLayers(bool base, bool overlays);
  void onClicked(QPoint pos);
  void rebuildCloud();
  void rebuildColors();
  void rebuildDetections();
  void rebuildTruth();
  void rebuildSpheres();
  void applyHighlight(int previous);
  void updatePlaceholderText();
  void requestRender();
};

}  // namespace orchard::gui
