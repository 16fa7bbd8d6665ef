#pragma once
// Sweeping one parameter over a range across the dataset, in the background,
// for any pipeline: the core's sweepParameter runs in a worker thread
// (progress bar, Cancel), and its points are plotted as the pipeline's
// trade-off curve (trunks: precision-recall, Total and the nearest band;
// apples: TPR against FPR) and as its rates against the value, with the best
// value (the pipeline's bestSweepPoint) marked and one click away.
#include <QStringList>
#include <QWidget>
#include <vector>

#include <memory>

#include "common/mailbox.h"
#include "common/worker_thread.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"

class QChart;
class QChartView;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;

namespace orchard::gui {

class SweepWorker;

class SweepPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SweepPanel(const orchard::PipelineInterface& pipeline, QWidget* parent = nullptr);
  ~SweepPanel() override;  // cancels and joins the worker thread

  // New inputs make a running sweep stale: it is cancelled.
  // The panel sweeps its own copy (FrameSet::clone), with its own caches.
  void setInputs(const orchard::FrameSet& frames);
  // The current values: every parameter but the swept one keeps its value.
  void setParams(const orchard::ParamSet& params);
  void setMatchRadius(double radius) { radius_ = radius; }

  // Selects the swept parameter (numeric keys only) and resets the range to
  // its spec's; false for an unknown or non-numeric key.
  bool setKey(const QString& key);
  QString key() const;
  // Clamped to the parameter's range (step to at least its spec step).
  void setRange(double from, double to, double step);
  double from() const;
  double to() const;
  double step() const;

  // Run / Cancel. start() is false when a sweep is running or cannot start
  // (the reason is in statusText()).
  bool start();
  void cancel();
  bool running() const { return running_; }

  // The last completed sweep.
  const std::vector<orchard::SweepPoint>& points() const { return points_; }
  QString sweptKey() const { return sweptKey_; }
  int bestIndex() const { return best_; }  // -1: none
  QString statusText() const;
  QString csv() const;  // sweepCsv of points(); empty before the first sweep
  // PR and metric-versus-parameter charts as PNG in `dir` (created if needed);
  // returns the paths written, empty without points or on a write error.
  // Files named PREFIX_sweep_KEY_pr.png and ..._metrics.png (prefix empty:
  // sweep_KEY_...): a report's charts carry its name, so a second report in
  // the same folder does not overwrite the first one's.
  QStringList saveCharts(const QString& dir, const QString& prefix = {});

  // For tests.
  QComboBox* keyCombo() const { return keys_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* cancelButton() const { return cancel_; }
  QPushButton* bestButton() const { return useBest_; }
  QProgressBar* progressBar() const { return progress_; }
  QChartView* prChartView() const { return prView_; }
  QChartView* metricChartView() const { return metricView_; }

 signals:
  void applyValue(const QString& key, double value);
  void sweepStarted();
  void progressChanged(int done, int total);
  void sweepFinished();
  void sweepCancelled();
  void sweepFailed(const QString& message);

 private:
  void onKeyChanged();
  void onDone(quint64 generation, const std::vector<orchard::SweepPoint>& points);
  void onFailed(quint64 generation, const QString& message);
  void onCancelled(quint64 generation);
  void onProgress(quint64 generation, int done, int total);
  void setRunning(bool on);
  void setStatus(const QString& text);
  void replot();
  QChart* makePrChart() const;
  QChart* makeMetricChart() const;
  QString labelOf(const QString& key) const;
  std::vector<orchard::MetricList> pointMetrics() const;
  QString metricLabel(const orchard::PipelineInterface::MetricRef& ref) const;
  QString tradeOffTitle() const;

  const orchard::PipelineInterface& pipeline_;
  std::shared_ptr<orchard::FrameSet> frames_;
  orchard::ParamSet params_;
  double radius_;
  std::vector<orchard::SweepPoint> points_;
  int sweptFrames_ = 0;
  QString sweptKey_, runningKey_;
  int best_ = -1;
  bool running_ = false;
  quint64 generation_ = 0;
  orchard::CancelToken token_;

  QComboBox* keys_ = nullptr;
  QDoubleSpinBox *from_ = nullptr, *to_ = nullptr, *step_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr, *useBest_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel *status_ = nullptr, *bestLabel_ = nullptr;
  QChartView *prView_ = nullptr, *metricView_ = nullptr;
  // Last, so destroyed first: the worker thread has ended before the
  // mailbox it answers to goes.
  Mailbox replies_;
  WorkerThread thread_{QStringLiteral("sweep")};
  SweepWorker* worker_ = nullptr;  // lives in thread_
};

// Lives in the panel's thread; runs one sweep per call.
class SweepWorker : public QObject {
  Q_OBJECT

 public:
  explicit SweepWorker(const orchard::PipelineInterface& pipeline) : pipeline_(pipeline) {}
  struct Job {
    std::shared_ptr<orchard::FrameSet> frames;  // used by this thread only while the job runs
    orchard::ParamSet params;
    std::string key;
    orchard::SweepRange range;
    double matchRadius = 0;
  };
  void run(quint64 generation, const Job& job, const orchard::CancelToken& cancel);

 signals:
  void done(quint64 generation, const std::vector<orchard::SweepPoint>& points);
  void failed(quint64 generation, const QString& message);
  void cancelled(quint64 generation);
  void progress(quint64 generation, int done, int total);

 private:
  const orchard::PipelineInterface& pipeline_;
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(std::vector<orchard::SweepPoint>)
