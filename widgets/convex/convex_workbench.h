#pragma once
// The convex-surface pipeline (CCVW 2014) in the workbench: the depth image
// (or its colour image) with the mesh, the rejected triangles by reason, the
// segments, the fruit's exact outlines and the person's categories drawn on
// it; a step control replays the region growing event by event (the seed,
// each joined and refused triangle with its hull distance, the segments so
// far); the hover tooltip describes the segment and the triangle under the
// cursor; below, the segments' points in 3D. Table I for the frame and the
// set, the metrics and the epsilon sweep come from the pipeline's interface.
//
// Ground truth a person adds is the paper's protocol: click a fruit (its
// exact label's box, else the segment's) and press 1/2/3 for C1/C2/C3; each
// is one undoable edit on the parameters' history, autosaved, committed to
// the frame's sidecar ("convex_fruit").
#include <optional>

#include "annotation/convex_truth.h"
#include "common/annotated_workbench.h"
#include "convex/convex_runner.h"

class QCheckBox;
class QLabel;
class QSlider;
class QSpinBox;
class QTabWidget;
class QTextBrowser;
class QTimer;
class QToolButton;

namespace orchard::gui {

class CloudView;
class ConvexImageView;

class ConvexWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  ConvexWorkbench();
  ~ConvexWorkbench() override;
  QString title() const override { return tr("Approximately convex surfaces (CCVW 2014)"); }
  // The line under the image: the growing's event, or why the picture is empty.
  QString stepDescription() const;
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

  // Annotation (convex_workbench_annotation.cpp).
  // Selects the fruit at an image pixel: its exact label's bounding box when
  // the frame has labels there, else the segment's; false on neither.
  bool selectAt(QPointF pixel);
  std::optional<orchard::ImageBox> selection() const { return selection_; }
  // The selected fruit's category (1..3), one undoable edit; false when
  // nothing is selected, nothing changes, or the frame is read-only.
  bool setCategory(int category);
  bool removeSelectedMark();

  // Stepping the growing: a trace event, or -1 for the finished segments.
  void setStep(int event);
  int traceLength() const;
  int step() const;  // the event shown, -1: finished
  // Replays the growing from its first event in kGrowingSeconds (the play
  // button, and every demo-mode frame), then shows the finished segments.
  static constexpr int kGrowingSeconds = 6, kGrowingFrameMs = 40;
  void playGrowing();
  void stopGrowing();
  bool growingPlays() const;
  // What the tooltip says about an image pixel (empty: nothing there).
  QString hoverText(QPointF pixel) const;

  // For tests and screenshots.
  ConvexImageView* imageView() const { return image_; }
  ConvexRunner& runner() { return runner_; }
  ConvexSnapshotPtr lastSnapshot() const { return snapshot_; }
  QTextBrowser* tablesView() const { return tables_; }
  CloudView* cloudView() const { return cloud_; }

 private:
  void showRun(ConvexSnapshotPtr snapshot);
  void advanceGrowing();
  void showTruth();
  void showTables();
  void showCloud();
  void hover(QPointF pixel);
  std::optional<orchard::Evaluation> evaluateOpenFrame() const override;
  void datasetScored(const DatasetScore& score) override;
  void addFigures(orchard::MetricsExport& m, const QString& reportPath) override;
  bool hasRun() const override { return snapshot_ != nullptr; }
  bool eventFilter(QObject* watched, QEvent* event) override;

  ConvexRunner runner_;
  std::shared_ptr<const orchard::convex::ConvexInput> input_;
  ConvexSnapshotPtr snapshot_;
  std::optional<orchard::ImageBox> selection_;
  QWidget* views_ = nullptr;
  ConvexImageView* image_ = nullptr;
  QSlider* stepSlider_ = nullptr;
  QSpinBox* stepSpin_ = nullptr;
  QToolButton* playGrowing_ = nullptr;
  QTimer* growTimer_ = nullptr;
  QLabel* stepText_ = nullptr;
  QCheckBox* colour_ = nullptr;
  CloudView* cloud_ = nullptr;
  QLabel* status_ = nullptr;
  QTabWidget* lower_ = nullptr;
  QTabWidget* details_ = nullptr;
  QTextBrowser* tables_ = nullptr;
  QString datasetText_;
  bool haveFrame_ = false;
};

}  // namespace orchard::gui
