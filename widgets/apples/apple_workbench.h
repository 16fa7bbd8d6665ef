#pragma once
// The apple pipeline (Biosystems Eng. 2016) in the workbench: the colour
// image with the stages' results and the ground truth beside the 3D view
// coloured by stage with the fitted spheres; below, the detections table,
// the paper's measures for the frame and the edit history. Apples are
// annotated on the image: double-click a fruit to add one (centre from the
// depth under the click), select one to change its diameter or delete it,
// accept or reject a detection. Edits and parameter changes share one undo
// stack; edits autosave and are committed to the frame's sidecar.
#include <QTimer>
#include <QUndoStack>

#include "apples/apple_batch.h"
#include "framework/cancel.h"

#include "apples/apple_runner.h"
#include "common/annotated_workbench.h"

class QTabWidget;
class QTableWidget;
class QTextBrowser;

namespace orchard::gui {

class AnnotationDocument;
class AppleImageView;
class StatusFilter;
class CloudView;

class AppleWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  AppleWorkbench();
  ~AppleWorkbench() override;
  QString title() const override { return tr("Red and bicoloured apples in RGB-D (Biosystems Eng. 2016)"); }
  QWidget* mainView() override { return views_; }
  QWidget* detailView() override;
  void populateViewMenu(QMenu* menu) override;
  LoadedFrame demoFrame() override;
  void setFrame(const LoadedFrame& frame) override;
  void setDemoMode(bool) override {}
  void demoTick() override {}
  void populateAnnotateMenu(QMenu* menu) override;
  nlohmann::json viewState() const override;
  void restoreViewState(const nlohmann::json& state) override;

  // Annotation (the gestures and the Annotate menu call these; so do tests).
  // Each is one undoable edit, false when there is nothing to do it on.
  bool addAppleAt(double u, double v);      // a fruit at image pixel (u, v), default diameter
  bool acceptSelectedDetection();           // G
  bool rejectSelectedDetection();           // F
  bool deleteSelectedApple();               // Delete
  bool growSelectedApple(double metres);    // + / - (1 mm), ] / [ (5 mm)
  void selectApple(int truthIndex);         // -1: none
  void selectDetection(int index);          // highlighted in the image, table and 3D view
  int selectedApple() const { return selectedTruth_; }
  int selectedDetection() const { return selectedDetection_; }
  double defaultDiameter() const { return defaultDiameter_; }
  void setDefaultDiameter(double metres);
  // Whether the truth labels every fruit: false (e.g. GRAP recordings) makes
  // unmatched detections "unlabelled" and FPR undefined.
  void setTruthExhaustive(bool on);

  // 3D colouring: by stage (grey, P_d, P_r, one colour per cluster) or the RGB.
  void setStageColours(bool on);
  bool stageColours() const { return stageColours_; }

  // For tests and screenshots.
  AppleImageView* imageView() const { return image_; }
  CloudView* cloudView() const { return cloud_; }
  static constexpr int kStatusColumn = 0;
  QTableWidget* table() const { return table_; }
  StatusFilter* statusFilter() const { return filter_; }
  QTextBrowser* metricsView() const { return metrics_; }  // the paper's tables (frame, dataset)
  AppleRunner& runner() { return runner_; }
  AppleSnapshotPtr lastSnapshot() const { return snapshot_; }

 private:
  void showRun(AppleSnapshotPtr snapshot);
  void showTruth();
  void showMetrics();
  void showCloud();
  void showSpheres();
  void fillTable(const orchard::Evaluation* evaluation);
  std::string frameMarkdown() const;  // the paper's tables for the open frame (empty truth included)
  bool eventFilter(QObject* watched, QEvent* event) override;
  // Scoring through the pipeline interface (AnnotatedWorkbench).
  std::optional<orchard::Evaluation> evaluateOpenFrame() const override;
  std::vector<MetricsPanel::ErrorItem> frameErrors(const orchard::Evaluation& evaluation) const override;
  void jumpTo(const MetricsPanel::ErrorItem& error) override;  // selects the apple or the detection
  void frameScored(const orchard::Evaluation* evaluation) override;  // the table's statuses
  void datasetScored(const DatasetScore& score) override;
  void addFigures(orchard::MetricsExport& m, const QString& reportPath) override;
  bool hasRun() const override { return snapshot_ != nullptr; }

  QString datasetText_;  // the dataset's tables, under the frame's

  AppleRunner runner_;
  QWidget* views_ = nullptr;  // splitter: image | 3D; the window parents it
  AppleImageView* image_ = nullptr;
  CloudView* cloud_ = nullptr;
  QTabWidget* details_ = nullptr;
  QTableWidget* table_ = nullptr;
  StatusFilter* filter_ = nullptr;
  QTextBrowser* metrics_ = nullptr;
  AppleSnapshotPtr snapshot_;
  std::shared_ptr<const orchard::PointCloud> shownCloud_;  // the one the 3D view has
  int selectedTruth_ = -1, selectedDetection_ = -1;
  double defaultDiameter_ = 0.075;  // m: a typical dessert apple (the paper's fruit: 60-90 mm)
  bool stageColours_ = true;
  bool haveFrame_ = false;
  bool syncing_ = false;  // the table is being filled or selected by us
};

}  // namespace orchard::gui
