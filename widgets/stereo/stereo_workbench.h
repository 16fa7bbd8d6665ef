#pragma once
// The stereo pipeline (ISCC 2019) in the workbench: the left and right images
// side by side (or blinking) with each segmentation stage as a layer and the
// ground-truth mask's outline; below them the disparity of the chosen matcher
// with its colour bar, the value under the cursor and its error map, the
// column curves of a chosen slice, and the trunk's points in 3D when the pair
// has a calibration. The epipolar line under the cursor is drawn in both
// images. The matcher and its parameters are in the parameter panel: a change
// re-runs only the disparity.
//
// Ground truth is a trunk mask per image, drawn on the images with the
// brush, eraser, polygon and flood-fill tools or taken from the segmentation,
// and a disparity per trunk (typed, or from the two masks' centroids). Each
// edit is one undoable step on the same history as the parameters, is
// autosaved, and is committed to the frame's sidecar (the masks as PNGs
// beside it).
#include <QTimer>

#include "common/annotated_workbench.h"
#include "stereo/stereo_runner.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QSpinBox;
class QTabWidget;
class QTextBrowser;

namespace orchard::gui {

class BandCurvePlot;
class CloudView;
class DisparityView;
class StereoImageView;

class StereoWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  StereoWorkbench();
  ~StereoWorkbench() override;
  QString title() const override { return tr("Trunks in stereo images (ISCC 2019)"); }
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

  // Annotation, each one undoable edit (false: nothing to edit, or read-only).
  bool brushStroke(int side, const QVector<QPoint>& path, int radius, bool erase);
  bool fillPolygon(int side, const QPolygon& polygon, bool erase);
  bool floodFill(int side, QPoint seed);          // the segmentation's region under the seed
  bool acceptSegmentation();                      // both images' final masks become the truth
  bool clearMask(int side);
  bool setTrunkDisparity(int side, double px);    // typed
  bool disparityFromMasks();                      // the two truth masks' centroid shift, both images
  void setTool(int tool);                         // StereoImageView::Tool, both views
  void setBlink(bool on);                         // one view alternating left and right

  // For tests and screenshots.
  StereoImageView* imageView(int side) const { return images_[side]; }
  DisparityView* disparityView() const { return disparity_; }
  BandCurvePlot* curvePlot() const { return curves_; }
  QTextBrowser* tablesView() const { return tables_; }
  StereoRunner& runner() { return runner_; }
  StereoSnapshotPtr lastSnapshot() const { return snapshot_; }
  cv::Mat truthMask(int side) const;  // the annotation (empty: none)

 private:
  void showRun(StereoSnapshotPtr snapshot);
  void showTruth();
  void showDisparity();
  void showTables();
  void showCloud();
  void hover(int side, QPointF pixel);
  bool editMask(int side, const cv::Mat& mask, const QString& what);
  cv::Mat editableMask(int side) const;
  orchard::stereo::StereoTruthImages truthImages() const;  // the files' truth with the annotation applied
  std::optional<orchard::Evaluation> evaluateOpenFrame() const override;
  void datasetScored(const DatasetScore& score) override;
  void addFigures(orchard::MetricsExport& m, const QString& reportPath) override;
  bool hasRun() const override { return snapshot_ != nullptr; }
  bool eventFilter(QObject* watched, QEvent* event) override;

  StereoRunner runner_;
  std::shared_ptr<const orchard::stereo::StereoInput> input_;
  StereoSnapshotPtr snapshot_;
  QWidget* views_ = nullptr;
  StereoImageView* images_[2] = {nullptr, nullptr};
  DisparityView* disparity_ = nullptr;
  QComboBox* direction_ = nullptr;
  QCheckBox* errorMap_ = nullptr;
  BandCurvePlot* curves_ = nullptr;
  QSpinBox* band_ = nullptr;
  CloudView* cloud_ = nullptr;
  QLabel* status_ = nullptr;
  QTabWidget* lower_ = nullptr;
  QTabWidget* details_ = nullptr;
  QTextBrowser* tables_ = nullptr;
  QString datasetText_;
  QTimer blink_;
  int blinkSide_ = 0;
  int demoStage_ = 0;
  bool haveFrame_ = false;
};

}  // namespace orchard::gui
