#pragma once
// Runs the stereo-trunks chain off the GUI thread, with the rules of every
// runner (common/run_scheduler.h). The worker owns the one ChainFrame, so its
// stage cache spans the chain: a T_O change re-runs the last stage, a matcher
// change re-runs from the disparity.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>

#include "common/run_scheduler.h"
#include "stereo_trunks/stereo_trunks_pipeline.h"
#include "trunks/pipeline_runner.h"

namespace orchard::gui {

// One run's outputs, copied (the worker reuses its buffers): the pair, the
// matcher's disparity and the trunk pipeline's snapshot of the cloud made
// from it (polar images, coins, detections).
struct ChainSnapshot {
  std::uint64_t generation = 0;
  orchard::ParamSet params;
  orchard::RunReport report;
  std::shared_ptr<const orchard::stereo::StereoInput> input;
  cv::Mat disparity;
  std::string matcher;
  int numDisparities = 0;
  TrunkSnapshotPtr trunks;

  static std::shared_ptr<const ChainSnapshot> of(const orchard::stereo_trunks::ChainFrame& frame,
                                                 const orchard::ParamSet& params, const orchard::RunReport& report,
                                                 std::uint64_t generation);
};
using ChainSnapshotPtr = std::shared_ptr<const ChainSnapshot>;

class ChainWorker;

class ChainRunner : public RunScheduler {
  Q_OBJECT

 public:
  explicit ChainRunner(QObject* parent = nullptr);
  void setInput(std::shared_ptr<const orchard::stereo::StereoInput> input);
  int workerRunsCompleted() const;
  ChainSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void finished(std::shared_ptr<const orchard::gui::ChainSnapshot> snapshot);

 private:
  void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) override;
  void onDone(quint64 generation, ChainSnapshotPtr snapshot);

  ChainWorker* worker_ = nullptr;
  ChainSnapshotPtr last_;
};

class ChainWorker : public QObject {
  Q_OBJECT

 public:
  void setInput(std::shared_ptr<const orchard::stereo::StereoInput> input) { frame_.setInput(std::move(input)); }
  void run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel);
  std::atomic<int> completed{0};

 signals:
  void done(quint64 generation, std::shared_ptr<const orchard::gui::ChainSnapshot> snapshot);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);

 private:
  orchard::stereo_trunks::ChainFrame frame_;
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::ChainSnapshotPtr)
