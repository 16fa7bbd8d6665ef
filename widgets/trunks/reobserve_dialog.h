#pragma once
// "View it as a sensor": a scan that is not one sensor's view (a plot scan,
// a map) is seen from a pose the user picks on its top view (position and
// heading by mouse or by number, height above the ground, pitch) with a
// sensor preset; the view is written beside the scan (or, where that folder
// is read-only, under the user's data folder) with the scan's tree map
// carried over as its sidecar, and joins the frame list.
//
// Not modal: the window (and demo mode) keeps running while it is open, and
// the re-observation runs off the GUI thread.
#include <QDialog>
#include <memory>
#include <optional>

#include "annotation/frame_truth.h"
#include "common/background_jobs.h"
#include "framework/cloud.h"
#include "synth/orchard_scene.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace orchard::gui {

class PoseMapView;

class ReobserveDialog : public QDialog {
  Q_OBJECT

 public:
  explicit ReobserveDialog(QWidget* parent = nullptr);

  // The scan (its file, the cloud, its tree map in the scan's x, y). Places
  // the sensor at the middle of the scan's west edge, looking east into it.
  void setScan(const QString& path, std::shared_ptr<const orchard::PointCloud> scan,
               const std::optional<orchard::FrameTruth>& treeMap);
  void setPose(double x, double y, double heightAboveGround, double yawDeg, double pitchDeg);
  void setSensor(const QString& presetId);
  orchard::VirtualCamera camera() const;
  // The pose as set: z is the height above the ground under x, y.
  orchard::SensorPose pose() const;
  QString sensorId() const;
  PoseMapView* map() const { return map_; }
  // Where the view of the current pose is written.
  QString outputPath() const;
  // Re-observes (off the GUI thread); created() or failed() follows.
  void reobserve();
  // A tree map derived from the scan itself (forestry/stem_map.h: the
  // breast-height slice), off the GUI thread, for a scan without a sidecar;
  // treeMapReady() follows.
  void deriveTreeMap();
  const std::optional<orchard::FrameTruth>& treeMap() const { return treeMap_; }
  bool busy() const { return busy_; }

 signals:
  void created(const QString& path);
  void failed(const QString& message);
  void treeMapReady(int stems);

 private:
  void syncMap();
  void setBusy(bool busy);

  QString path_;
  std::shared_ptr<const orchard::PointCloud> scan_;
  std::optional<orchard::FrameTruth> treeMap_;
  PoseMapView* map_;
  QComboBox* sensor_;
  QDoubleSpinBox *x_, *y_, *height_, *yaw_, *pitch_;
  QSpinBox* seed_;
  QPushButton* go_;
  QPushButton* derive_;
  QLabel* status_;
  bool busy_ = false;
  BackgroundJobs jobs_;  // last, so a running job is waited for first
};

}  // namespace orchard::gui
