#pragma once
// What every pipeline's workbench has in common around annotation and
// scoring: the one undo stack of the pipeline, the parameter model and the
// annotation document on it, the open frame, committing, File > Export, and
// (annotated_workbench_scoring.cpp) the Metrics tab (frame and dataset, ▲/▼
// against the previous parameter set), the Sweep tab and the dataset scorer,
// all through the pipeline's interface. A pipeline's workbench derives from
// this and adds its views.
#include <QString>
#include <QStringList>
#include <QUndoStack>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/background_jobs.h"
#include "common/metrics_panel.h"
#include "common/workbench.h"
#include "eval/metrics_export.h"
#include "framework/pipeline_interface.h"

class QTabWidget;

namespace orchard::gui {

class AnnotationDocument;
class DatasetScorer;
class SweepPanel;
struct DatasetScore;

class AnnotatedWorkbench : public PipelineWorkbench {
  Q_OBJECT

 public:
  // The pipeline's interface names the presets and the provenance, and
  // scores the frames.
  explicit AnnotatedWorkbench(const orchard::PipelineInterface& pipeline);
  ~AnnotatedWorkbench() override;  // commits the open frame's annotations

  ParamModel* model() override { return model_; }
  QUndoStack* undoStack() override { return &undo_; }
  bool commitAnnotations() override;
  void populateExportMenu(QMenu* menu) override;
  AnnotationDocument* annotations() const { return doc_; }
  QString name() const override { return QString::fromStdString(pipeline_.id()); }
  std::vector<ParamGroup> paramGroups() const override { return paramGroupsOf(pipeline_); }
  void setFrames(const QStringList& paths) override;  // the dataset the scorer and the sweep use

  // For tests and exports.
  MetricsPanel* metricsPanel() const { return metricsPanel_; }
  SweepPanel* sweepPanel() const { return sweep_; }
  DatasetScorer* scorer() const { return scorer_; }
  int datasetFrameCount() const { return static_cast<int>(datasetPaths_.size()); }

  // Exports (the menu entries call these after asking for a file name). The
  // metrics report holds the dataset (scored at the current parameters, each
  // frame's table) or else the open frame, the sweep's plots and CSV, and the
  // pipeline's annotated screenshots (addFigures).
  bool exportTruth(const QString& path);
  bool exportMetrics(const QString& path);

 protected:
  // Commits the previous frame and opens this one's annotations.
  void openAnnotations(const LoadedFrame& frame);
  // exportProvenance of the open frame and its sidecar.
  nlohmann::json provenance() const;
  // "Save annotations" and a disabled line that explains the gestures.
  void addSaveAndHelp(QMenu* menu, const QString& gestures);

  // Scoring (annotated_workbench_scoring.cpp). wireScoring adds the Metrics
  // and Sweep tabs at `index` of `tabs`; scoreFrame shows the open frame's
  // figures (call it after each run; edits call it themselves).
  void wireScoring(QTabWidget* tabs, int index);
  void scoreFrame();
  // The open frame's last run scored against its annotations; nullopt when
  // it has none (or has not run).
  virtual std::optional<orchard::Evaluation> evaluateOpenFrame() const = 0;
  // The open frame's misses and false detections, for the error list.
  virtual std::vector<MetricsPanel::ErrorItem> frameErrors(const orchard::Evaluation&) const { return {}; }
  virtual void jumpTo(const MetricsPanel::ErrorItem&) {}
  // After each score of the open frame (nullptr: not scored), e.g. for the
  // detection table's status column.
  virtual void frameScored(const orchard::Evaluation*) {}
  // After each dataset score (e.g. to show the paper's tables too).
  virtual void datasetScored(const DatasetScore&) {}
  // Screenshots of the views for a report at `reportPath` (addFigure).
  virtual void addFigures(orchard::MetricsExport& m, const QString& reportPath) = 0;
  // Whether the pipeline has run on the open frame (exports need it).
  virtual bool hasRun() const = 0;
  int currentDatasetIndex() const;
  const orchard::PipelineInterface& pipeline() const { return pipeline_; }

  QUndoStack undo_;  // first: the model and the document push onto it
  ParamModel* model_ = nullptr;
  AnnotationDocument* doc_ = nullptr;
  QString framePath_;
  QStringList frames_;

 private:
  void loadDataset(const QStringList& paths);
  void useDataset(quint64 generation, std::shared_ptr<orchard::FrameSet> frames, QStringList paths);

  const orchard::PipelineInterface& pipeline_;
  MetricsPanel* metricsPanel_ = nullptr;
  SweepPanel* sweep_ = nullptr;
  DatasetScorer* scorer_ = nullptr;
  QStringList datasetPaths_;  // frames the scorer holds, in its order
  quint64 datasetGeneration_ = 0;
  bool baselinePending_ = false;  // coalesces the changed() of one preset into one baseline
  BackgroundJobs datasetJobs_;    // last, so a running dataset load is waited for first
};

}  // namespace orchard::gui
