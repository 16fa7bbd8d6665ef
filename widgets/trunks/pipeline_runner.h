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
#include <QTimer>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline.h"
#include "common/run_scheduler.h"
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
  // Each stage's cache key in the run (framework/pipeline.h): it covers the
  // input and every parameter up to that stage, so two snapshots of one
  // runner with equal keys up to a stage have the same outputs up to it.
  std::vector<std::uint64_t> stageKeys;

  // Whether this snapshot's outputs up to stage `stageId` are `other`'s (a
  // view then redraws only what the later stages changed).
  bool sameOutputsUpTo(const TrunkFrameSnapshot& other, const std::string& stageId) const;

  static std::shared_ptr<const TrunkFrameSnapshot> of(const orchard::trunks::TrunkFrame& frame,
                                                      const orchard::ParamSet& params,
                                                      std::uint64_t generation);
};

using TrunkSnapshotPtr = std::shared_ptr<const TrunkFrameSnapshot>;

class TrunkWorker;

class TrunkRunner : public RunScheduler {
  Q_OBJECT

 public:
  explicit TrunkRunner(QObject* parent = nullptr);

  // A new input invalidates every stage and makes any running result stale.
  void setFrame(std::shared_ptr<const orchard::PointCloud> cloud);

  // Pipeline runs the worker completed, stale ones included. Thread-safe: a
  // test can wait for a run to finish without delivering its result.
  int workerRunsCompleted() const;
  const orchard::RunReport& lastReport() const { return lastReport_; }
  int lastFirstRecomputed() const { return lastReport_.firstRecomputed; }
  TrunkSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void finished(std::shared_ptr<const orchard::gui::TrunkFrameSnapshot> snapshot,
                orchard::RunReport report);

 private:
  void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) override;
  void onDone(quint64 generation, TrunkSnapshotPtr snapshot, orchard::RunReport report);

  TrunkWorker* worker_ = nullptr;
  orchard::RunReport lastReport_;
  TrunkSnapshotPtr last_;
};

// Lives in the runner's worker thread; its calls are posted there, in order, so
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
