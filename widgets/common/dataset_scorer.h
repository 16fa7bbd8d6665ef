#pragma once
// Scores the whole dataset while the user tunes, for any pipeline: every
// frame is run off the GUI thread and scored against its ground truth. The
// worker holds the pipeline's FrameSet, whose frames keep their stage caches
// between runs, so a parameter change re-runs only the stages from that
// parameter's on, on every frame. Same request discipline as the pipeline
// runners: requests are debounced, a newer one cancels the running one, and a
// result whose generation is not the newest is dropped.
//
// Annotations change while the user works: updateTruth() re-scores the last
// run's detections against the new truth without re-running the pipeline.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QTimer>
#include <optional>
#include <vector>

#include <memory>
#include <nlohmann/json.hpp>

#include "annotation/frame_truth.h"
#include "common/mailbox.h"
#include "common/worker_thread.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"

namespace orchard::gui {

struct DatasetScore {
  std::optional<orchard::Evaluation> total;                  // over the annotated frames
  std::vector<std::optional<orchard::Evaluation>> perFrame;  // nullopt: no truth (or run failed)
  int annotatedFrames = 0;
  double ms = 0;  // wall time of the run (or re-score) in the worker
  quint64 generation = 0;
  orchard::ParamSet params;  // the values the detections come from
  // Per frame, the run's results JSON ("stages" tells which were reused from
  // the cache). Empty when only the truth changed (rescoredOnly).
  std::vector<nlohmann::json> results;
  bool rescoredOnly = false;
  // Per frame: empty, or why its pipeline run failed (e.g. no ground plane);
  // such a frame is left out of the scores rather than failing the dataset.
  std::vector<QString> frameErrors;
};

class DatasetScorerWorker;

class DatasetScorer : public QObject {
  Q_OBJECT

 public:
  explicit DatasetScorer(const orchard::PipelineInterface& pipeline, QObject* parent = nullptr);
  ~DatasetScorer() override;  // cancels and joins the worker thread

  // New inputs invalidate every frame's cache and make running results stale.
  void setInputs(std::shared_ptr<orchard::FrameSet> frames);
  // One frame's ground truth changed (nullopt: no longer annotated). Re-scores
  // the last complete run without re-running the pipeline, unless a run is
  // about to start anyway (then that run uses the new truth).
  void updateTruth(int frameIndex, std::optional<orchard::FrameTruth> truth);
  void setMatchRadius(double radius);  // default: the pipeline's

  // Debounced: the run starts debounceMs() after the last request.
  void requestScore(const orchard::ParamSet& params);
  void scoreNow(const orchard::ParamSet& params);  // no debounce; still supersedes
  void cancel();                                   // running and pending requests are dropped

  void setDebounceMs(int ms) { debounce_.setInterval(ms); }
  int debounceMs() const { return debounce_.interval(); }

  int frameCount() const { return frameCount_; }
  quint64 generation() const { return generation_; }
  bool busy() const { return inFlight_ > 0 || debounce_.isActive(); }
  int runCount() const { return runCount_; }              // pipeline runs handed to the worker
  int scoredCount() const { return scoredCount_; }        // results delivered by scored()
  int discardedCount() const { return discardedCount_; }  // stale or cancelled results dropped
  const std::optional<DatasetScore>& lastScore() const { return last_; }

 signals:
  void started(quint64 generation);
  void progress(int framesDone, int frames);  // of the current run
  void scored(const orchard::gui::DatasetScore& score);
  // The run failed as a whole (bad evaluation options, frame index out of
  // range...); frames whose pipeline failed are reported in frameErrors and
  // also here, naming them.
  void failed(const QString& message);

 private:
  void dispatch();
  void supersede();  // a newer request exists: cancel the running one
  void onDone(quint64 generation, const orchard::gui::DatasetScore& score);
  void onFailed(quint64 generation, const QString& message);
  void onCancelled(quint64 generation);
  void onProgress(quint64 generation, int done, int total);

  DatasetScorerWorker* worker_ = nullptr;  // lives in thread_
  QTimer debounce_;
  orchard::ParamSet pending_;
  orchard::CancelToken token_;
  quint64 generation_ = 0;
  int frameCount_ = 0;
  int inFlight_ = 0;
  int runCount_ = 0, scoredCount_ = 0, discardedCount_ = 0;
  std::optional<DatasetScore> last_;
  // Last, so destroyed first: the worker thread has ended before the
  // mailbox it answers to goes.
  Mailbox replies_;
  WorkerThread thread_{QStringLiteral("dataset-scorer")};
};

// Lives in the scorer's worker thread; its calls are posted there, in order, so
// input and truth changes never overlap a run.
class DatasetScorerWorker : public QObject {
  Q_OBJECT

 public:
  explicit DatasetScorerWorker(const orchard::PipelineInterface& pipeline)
      : pipeline_(pipeline), radius_(pipeline.defaultMatchRadius()) {}
  void setInputs(std::shared_ptr<orchard::FrameSet> frames);
  void setTruth(int frameIndex, std::optional<orchard::FrameTruth> truth);
  void setMatchRadius(double radius) { radius_ = radius; }
  void run(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& cancel);
  void rescore(quint64 generation);

 signals:
  void done(quint64 generation, const orchard::gui::DatasetScore& score);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);
  void progress(quint64 generation, int done, int total);

 private:
  DatasetScore score(quint64 generation) const;  // the committed run against the current truth

  const orchard::PipelineInterface& pipeline_;
  std::shared_ptr<orchard::FrameSet> frames_;
  double radius_;
  // Whether every frame holds the last complete run: a run cancelled part
  // way leaves frames of two parameter sets, which are never re-scored (the
  // newer run that cancelled it scores them).
  bool committed_ = false;
  orchard::ParamSet params_;
  std::vector<QString> frameErrors_;
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::DatasetScore)
