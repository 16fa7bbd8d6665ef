#pragma once
// Runs the stereo pipeline off the GUI thread, with the rules of every runner
// (common/run_scheduler.h): the worker owns the one StereoFrame and so its
// stage cache (a matcher change re-runs only the disparity), requests are
// debounced, a newer one cancels the running one, stale results are dropped,
// and the GUI only sees immutable snapshots of one run each.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>

#include "common/run_scheduler.h"
#include "framework/pipeline.h"
#include "stereo/stereo_pipeline.h"

namespace orchard::gui {

// What the views draw: the input (shared, immutable) and copies of every
// stage's output (the worker overwrites its frame on the next run).
struct StereoSnapshot {
  std::uint64_t generation = 0;
  orchard::ParamSet params;
  orchard::RunReport report;
  std::shared_ptr<const orchard::stereo::StereoInput> input;
  orchard::stereo::Segmentation seg[2];
  cv::Mat disparity[2];
  std::string matcher;
  int numDisparities = 0;
  orchard::PointCloud cloud;

  static std::shared_ptr<const StereoSnapshot> of(const orchard::stereo::StereoFrame& frame,
                                                  const orchard::ParamSet& params, const orchard::RunReport& report,
                                                  std::uint64_t generation);
};
using StereoSnapshotPtr = std::shared_ptr<const StereoSnapshot>;

class StereoWorker;

class StereoRunner : public RunScheduler {
  Q_OBJECT

 public:
  explicit StereoRunner(QObject* parent = nullptr);
  void setInput(std::shared_ptr<const orchard::stereo::StereoInput> input);
  int workerRunsCompleted() const;
  StereoSnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void finished(std::shared_ptr<const orchard::gui::StereoSnapshot> snapshot);

 private:
  void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) override;
  void onDone(quint64 generation, StereoSnapshotPtr snapshot);

  StereoWorker* worker_ = nullptr;
  StereoSnapshotPtr last_;
};

class StereoWorker : public QObject {
  Q_OBJECT

 public:
  void setInput(std::shared_ptr<const orchard::stereo::StereoInput> input) { frame_.setInput(std::move(input)); }
  void run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel);
  std::atomic<int> completed{0};

 signals:
  void done(quint64 generation, std::shared_ptr<const orchard::gui::StereoSnapshot> snapshot);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);

 private:
  orchard::stereo::StereoFrame frame_;
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::StereoSnapshotPtr)
