#pragma once
// The trunk pipeline in the workbench: polar view and 3D view side by side,
// the detections table below, one selection shared by the three, and the
// pipeline re-run in a worker thread on every parameter change.
#include <QUndoStack>

#include "trunks/pipeline_runner.h"
#include "trunks/trunk_batch.h"
#include "common/annotated_workbench.h"
#include "trunks/trunk_eval.h"

class QLabel;
class QTabWidget;

namespace orchard::gui {

// The misses (by the truth's index) and false positives (by the accepted
// detection's index) of a frame's evaluation, nearest first, for the metrics
// panel's error list; indices that fit neither list are skipped.
std::vector<MetricsPanel::ErrorItem> trunkErrorItems(const orchard::TrunkEvaluation& evaluation,
                                                     const std::vector<orchard::DetectedTrunk>& accepted,
                                                     const orchard::FrameTruth& truth);

class AnnotationDocument;
class AnnotationTool;
class CloudView;
class CoinPlayer;
class DetectionTable;
class PolarView;
class ReobserveDialog;
class SelectionLink;
class TopDownView;

class TrunkWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  TrunkWorkbench();
  ~TrunkWorkbench() override;
  QString title() const override { return tr("Trunks from shadows (Durand-Petiteville et al., RA-L 2018)"); }
  QWidget* mainView() override { return views_; }
  QWidget* detailView() override;
  void populateViewMenu(QMenu* menu) override;
  LoadedFrame demoFrame() override;
  void setFrame(const LoadedFrame& frame) override;
  void setDemoMode(bool on) override;
  void demoTick() override;
  void populateAnnotateMenu(QMenu* menu) override;
  nlohmann::json viewState() const override;
  void restoreViewState(const nlohmann::json& state) override;

  // For tests and screenshots.
  PolarView* polarView() const { return polar_; }
  CoinPlayer* coinPlayer() const { return player_; }
  CloudView* cloudView() const { return cloud_; }
  DetectionTable* table() const { return table_; }
  TopDownView* topDownView() const { return topDown_; }
  TrunkRunner& runner() { return runner_; }
  AnnotationTool* annotationTool() const { return tool_; }
  SelectionLink* selection() const { return link_; }
  TrunkSnapshotPtr lastSnapshot() const { return snapshot_; }
  // "View it as a sensor" (trunk_workbench_reobserve.cpp): the bar shown over
  // the views when the open cloud is not one sensor's view, and the dialog
  // that re-observes it from a pose (created on first use).
  QWidget* notSingleViewBar() const { return viewBar_; }
  ReobserveDialog* openReobserveDialog();

 private:
  void showRun(TrunkSnapshotPtr snapshot, const orchard::RunReport& report);
  void showTruth();
  void checkViewpointOf(const LoadedFrame& frame);
  QWidget* makeViewBar();
  // trunk_workbench_scoring.cpp: the frame's evaluation and errors.
  std::optional<orchard::Evaluation> evaluateOpenFrame() const override;
  std::vector<MetricsPanel::ErrorItem> frameErrors(const orchard::Evaluation& evaluation) const override;
  void jumpTo(const MetricsPanel::ErrorItem& error) override;
  void frameScored(const orchard::Evaluation* evaluation) override;
  void addFigures(orchard::MetricsExport& m, const QString& reportPath) override;
  bool hasRun() const override { return snapshot_ != nullptr; }

  TrunkRunner runner_;
  QWidget* views_ = nullptr;  // owns the bar and the polar, top-down and 3D views
  QWidget* viewBar_ = nullptr;
  QLabel* viewBarText_ = nullptr;
  ReobserveDialog* reobserve_ = nullptr;
  std::shared_ptr<const orchard::PointCloud> cloudShown_;  // the open frame's cloud, for re-observing
  QTabWidget* views2d_ = nullptr;
  PolarView* polar_ = nullptr;
  CoinPlayer* player_ = nullptr;
  TopDownView* topDown_ = nullptr;
  CloudView* cloud_ = nullptr;
  DetectionTable* table_ = nullptr;
  QTabWidget* details_ = nullptr;  // detections, history (and metrics, sweeps)
  SelectionLink* link_ = nullptr;
  AnnotationTool* tool_ = nullptr;
  TrunkSnapshotPtr snapshot_;
  bool fitted_ = false;
  bool levelChosen_ = false;  // the first run shows I_N; later ones keep the level shown
};

}  // namespace orchard::gui
