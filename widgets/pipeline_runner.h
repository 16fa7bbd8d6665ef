#pragma once
// Runs the trunk pipeline off the GUI thread. The worker owns the one
// TrunkFrame (and so the per-frame cache: a parameter change re-runs only its
// stage and those after it); the GUI only ever sees immutable snapshots, each
// produced by exactly one run, so no view can show a mix of two runs.
//
// Requests are debounced (a slider drag asks on every move) and a newer
// request cancels the running one; a result whose generation is not the
// newest is dropped, never shown.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QThread>
#include <QTimer>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::gui {

// Deep copies (cv::Mat cloned) of a run's outputs: the worker reuses its
// buffers on the next run, so sharing them would let a view change under it.
struct TrunkFrameSnapshot {
  std::uint64_t generation = 0;
  orchard::ParamSet params;  // the values that produced this snapshot
  std::shared_ptr<const orchard::PointCloud> cloud;
  orchard::trunks::GroundPlane plane;
  Eigen::Isometry3f groundFromInput = Eigen::Isometry3f::Identity();
  std::vector<std::uint32_t> groundIndices;  // XYZ_P as indices into cloud (3D colouring)
  std::vector<orchard::trunks::PolarImage> polar;
  std::vector<orchard::trunks::ConcavityLevel> concavity;
  orchard::trunks::Selection selection;

  static std::shared_ptr<const TrunkFrameSnapshot> of(const orchard::trunks::TrunkFrame& frame,
                                                      const orchard::ParamSet& params,
                                                      std::uint64_t generation);
};

using TrunkSnapshotPtr = std::shared_ptr<const TrunkFrameSnapshot>;

class TrunkWorker;

class TrunkRunner : public QObject {
  Q_OBJECT

 public:
  explicit TrunkRunner(QObject* parent = nullptr);
  ~TrunkRunner() override;  // cancels and joins the worker thread

  // A new input invalidates every stage and makes any running result stale.
  void setFrame(std::shared_ptr<const orchard::PointCloud> cloud);
  // Debounced: the run starts debounceMs() after the last request.
  void requestRun(const orchard::ParamSet& params);
  // Starts now (loading a file, pressing "Run"); still supersedes older runs.
  void runNow(const orchard::ParamSet& params);
  void cancel();  // the running and pending requests are dropped

  void setDebounceMs(int ms) { debounce_.setInterval(ms); }
  int debounceMs() const { return debounce_.interval(); }

  // For tests and the status bar.
  int runCount() const { return runCount_; }            // runs handed to the worker
  int finishedCount() const { return finishedCount_; }  // results delivered by finished()
  int discardedCount() const { return discardedCount_; }  // stale or cancelled results dropped
  // Pipeline runs the worker completed, stale ones included. Thread-safe: a
  // test can wait for a run to finish without delivering its result.
  int workerRunsCompleted() const;
  std::uint64_t generation() const { return generation_; }
  bool busy() const { return inFlight_ > 0 || debounce_.isActive(); }
  const orchard::RunReport& lastReport() const { return lastReport_; }
  int lastFirstRecomputed() const { return lastReport_.firstRecomputed; }
  TrunkSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void started(quint64 generation);
  void finished(std::shared_ptr<const orchard::gui::TrunkFrameSnapshot> snapshot,
                orchard::RunReport report);
  void failed(const QString& message);  // a stage threw (bad input, no ground plane...)

 private:
  void dispatch();
  void onDone(quint64 generation, TrunkSnapshotPtr snapshot, orchard::RunReport report);
  void onFailed(quint64 generation, const QString& message);
  void onCancelled(quint64 generation);
  void supersede();  // a newer request exists: cancel the running one

  QThread thread_;
  TrunkWorker* worker_ = nullptr;
  QTimer debounce_;
  orchard::ParamSet pending_;
  orchard::CancelToken token_;
  std::uint64_t generation_ = 0;
  int inFlight_ = 0;
  int runCount_ = 0, finishedCount_ = 0, discardedCount_ = 0;
  orchard::RunReport lastReport_;
  TrunkSnapshotPtr last_;
};

// Lives in the runner's thread; its slots are invoked queued, in order, so
// setCloud and runs never overlap.
class TrunkWorker : public QObject {
  Q_OBJECT

 public:
  void setCloud(std::shared_ptr<const orchard::PointCloud> cloud);
  void run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel);
  std::atomic<int> completed{0};

 signals:
  void done(quint64 generation, std::shared_ptr<const orchard::gui::TrunkFrameSnapshot> snapshot,
            orchard::RunReport report);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);

 private:
  orchard::trunks::TrunkFrame frame_;
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::TrunkSnapshotPtr)
Q_DECLARE_METATYPE(orchard::RunReport)
