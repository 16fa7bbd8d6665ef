#pragma once
// The trunk pipeline in the workbench: polar view and 3D view side by side,
// the detections table below, one selection shared by the three, and the
// pipeline re-run in a worker thread on every parameter change.
#include <QUndoStack>

#include "trunks/pipeline_runner.h"
#include "trunks/trunk_batch.h"
#include "common/annotated_workbench.h"

class QTabWidget;

namespace orchard::gui {

class AnnotationDocument;
class AnnotationTool;
class CloudView;
class DatasetScorer;
class DetectionTable;
class MetricsPanel;
class SweepPanel;
struct DatasetScore;
class PolarView;
class SelectionLink;
class TopDownView;

class TrunkWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  TrunkWorkbench();
  ~TrunkWorkbench() override;
  QString name() const override { return "trunks"; }
  QString title() const override { return tr("Trunks from shadows (Durand-Petiteville et al., RA-L 2018)"); }
  std::vector<ParamGroup> paramGroups() const override;
  QWidget* mainView() override { return views_; }
  QWidget* detailView() override;
  void populateViewMenu(QMenu* menu) override;
  LoadedFrame demoFrame() override;
  void setFrame(const LoadedFrame& frame) override;
  void setDemoMode(bool on) override;
  void demoTick() override;
  void populateAnnotateMenu(QMenu* menu) override;
  void setFrames(const QStringList& paths) override;
  nlohmann::json viewState() const override;
  void restoreViewState(const nlohmann::json& state) override;

  // For tests and screenshots.
  PolarView* polarView() const { return polar_; }
  CloudView* cloudView() const { return cloud_; }
  DetectionTable* table() const { return table_; }
  TopDownView* topDownView() const { return topDown_; }
  TrunkRunner& runner() { return runner_; }
  AnnotationTool* annotationTool() const { return tool_; }
  SelectionLink* selection() const { return link_; }
  TrunkSnapshotPtr lastSnapshot() const { return snapshot_; }
  MetricsPanel* metricsPanel() const { return metrics_; }
  SweepPanel* sweepPanel() const { return sweep_; }
  DatasetScorer* scorer() const { return scorer_; }
  int datasetFrameCount() const { return static_cast<int>(datasetPaths_.size()); }
  bool exportMetrics(const QString& path) override;

 private:
  void showRun(TrunkSnapshotPtr snapshot, const orchard::RunReport& report);
  void showTruth();
  // trunk_workbench_scoring.cpp: live metrics of the frame and the dataset.
  void wireScoring();
  void loadDataset(const QStringList& paths);
  void useDataset(quint64 generation, std::vector<trunks::TrunkBatchInput> inputs, QStringList paths);
  void scoreFrame();
  void showDatasetScore(const DatasetScore& score);
  void jumpTo(double x, double y, bool missed, int index);
  int currentDatasetIndex() const;

  TrunkRunner runner_;
  QWidget* views_ = nullptr;  // owns the polar, top-down and 3D views (a splitter)
  QTabWidget* views2d_ = nullptr;
  PolarView* polar_ = nullptr;
  TopDownView* topDown_ = nullptr;
  CloudView* cloud_ = nullptr;
  DetectionTable* table_ = nullptr;
  QTabWidget* details_ = nullptr;  // detections, history (and metrics, sweeps)
  SelectionLink* link_ = nullptr;
  AnnotationTool* tool_ = nullptr;
  TrunkSnapshotPtr snapshot_;
  MetricsPanel* metrics_ = nullptr;
  SweepPanel* sweep_ = nullptr;
  DatasetScorer* scorer_ = nullptr;
  QStringList datasetPaths_;     // frames the scorer holds, in its order
  quint64 datasetGeneration_ = 0;
  bool baselinePending_ = false;  // coalesces the changed() of one preset into one baseline
  bool fitted_ = false;
};

}  // namespace orchard::gui
