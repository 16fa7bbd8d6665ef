#pragma once
// Runs the apple pipeline off the GUI thread, as TrunkRunner does for trunks
// (same rules, see pipeline_runner.h): the worker owns the one AppleFrame and
// so its stage cache; requests are debounced; a newer request cancels the
// running one; a result whose generation is not the newest is dropped; the
// GUI only sees immutable snapshots, each from exactly one run.
//
// A separate class rather than a template shared with TrunkRunner: moc does
// not take class templates, and TrunkRunner's API is used as it is.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QTimer>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "apples/apple_pipeline.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline.h"
#include "common/run_scheduler.h"

namespace orchard::gui {

// Copies of what the views draw. The inputs (cloud, images) are immutable and
// shared; every stage output is copied, because the worker overwrites its
// frame on the next run.
struct AppleSnapshot {
  std::uint64_t generation = 0;
  orchard::ParamSet params;  // the values that produced this snapshot
  orchard::RunReport report;  // each stage's time and counts
  std::shared_ptr<const orchard::PointCloud> cloud;  // camera frame
  std::shared_ptr<const orchard::RgbdFrame> rgbd;    // null for a cloud-only frame
  std::optional<orchard::CameraIntrinsics> intrinsics;
  cv::Mat color;  // BGR; the RGB-D colour, else the organized cloud's rgb; empty without either
  orchard::apples::IndexList distanceKept, colorKept;
  std::vector<orchard::apples::IndexList> clusters;
  std::vector<orchard::apples::HoughCircle> circles;
  std::vector<orchard::apples::Sphere> spheres;
  std::vector<orchard::apples::Apple> apples;

  static std::shared_ptr<const AppleSnapshot> of(const orchard::apples::AppleFrame& frame,
                                                 const orchard::ParamSet& params, const orchard::RunReport& report,
                                                 std::uint64_t generation);
};

using AppleSnapshotPtr = std::shared_ptr<const AppleSnapshot>;

class AppleWorker;

class AppleRunner : public RunScheduler {
  Q_OBJECT

 public:
  explicit AppleRunner(QObject* parent = nullptr);

  // A new input invalidates every stage and makes any running result stale.
  void setRgbd(std::shared_ptr<const orchard::RgbdFrame> frame);
  void setCloud(std::shared_ptr<const orchard::PointCloud> cloud);

  int workerRunsCompleted() const;  // thread-safe
  int lastFirstRecomputed() const { return last_ ? last_->report.firstRecomputed : -1; }
  AppleSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void finished(std::shared_ptr<const orchard::gui::AppleSnapshot> snapshot);

 private:
  void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) override;
  void onDone(quint64 generation, AppleSnapshotPtr snapshot);

  AppleWorker* worker_ = nullptr;
  AppleSnapshotPtr last_;
};

// Lives in the runner's worker thread; its calls are posted there, in order, so input
// changes and runs never overlap.
class AppleWorker : public QObject {
  Q_OBJECT

 public:
  void setRgbd(std::shared_ptr<const orchard::RgbdFrame> frame);
  void setCloud(std::shared_ptr<const orchard::PointCloud> cloud);
  void run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel);
  std::atomic<int> completed{0};

 signals:
  void done(quint64 generation, std::shared_ptr<const orchard::gui::AppleSnapshot> snapshot);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);

 private:
  orchard::apples::AppleFrame frame_;
  QString inputError_;  // a frame that could not be set: every run reports it
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::AppleSnapshotPtr)
