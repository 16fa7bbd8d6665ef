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
#include <QThread>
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

class AppleRunner : public QObject {
  Q_OBJECT

 public:
  explicit AppleRunner(QObject* parent = nullptr);
  ~AppleRunner() override;  // cancels and joins the worker thread

  // A new input invalidates every stage and makes any running result stale.
  void setRgbd(std::shared_ptr<const orchard::RgbdFrame> frame);
  void setCloud(std::shared_ptr<const orchard::PointCloud> cloud);
  void requestRun(const orchard::ParamSet& params);  // debounced
  void runNow(const orchard::ParamSet& params);       // still supersedes older runs
  void cancel();

  void setDebounceMs(int ms) { debounce_.setInterval(ms); }
  int debounceMs() const { return debounce_.interval(); }

  int runCount() const { return runCount_; }
  int finishedCount() const { return finishedCount_; }
  int discardedCount() const { return discardedCount_; }
  int workerRunsCompleted() const;  // thread-safe
  std::uint64_t generation() const { return generation_; }
  bool busy() const { return inFlight_ > 0 || debounce_.isActive(); }
  int lastFirstRecomputed() const { return last_ ? last_->report.firstRecomputed : -1; }
  AppleSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void started(quint64 generation);
  void finished(std::shared_ptr<const orchard::gui::AppleSnapshot> snapshot);
  void failed(const QString& message);

 private:
  void dispatch();
  void onDone(quint64 generation, AppleSnapshotPtr snapshot);
  void onFailed(quint64 generation, const QString& message);
  void onCancelled(quint64 generation);
  void supersede();

  QThread thread_;
  AppleWorker* worker_ = nullptr;
  QTimer debounce_;
  orchard::ParamSet pending_;
  orchard::CancelToken token_;
  std::uint64_t generation_ = 0;
  int inFlight_ = 0;
  int runCount_ = 0, finishedCount_ = 0, discardedCount_ = 0;
  AppleSnapshotPtr last_;
};

// Lives in the runner's thread; its slots run queued and in order, so input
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
