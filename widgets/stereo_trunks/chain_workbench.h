#pragma once
// The stereo-trunks chain in the workbench: the pair's left image, the
// matcher's disparity (or its error against the truth) and the trunk
// pipeline's polar images with their coins and detections, side by side;
// the Metrics and Sweep tabs below score the trunks (Table II) and the
// disparity. The matcher and every trunk parameter are in the parameter
// panel, and the chain's one cache re-runs only what a change needs (a T_O
// change: the selection; the matcher: everything from the disparity). The
// trunks' ground truth is the sidecar's, shown on the polar view; it is
// annotated in the trunk workbench (on the pair's cloud).
#include <QTimer>

#include "common/annotated_workbench.h"
#include "stereo_trunks/chain_runner.h"

class QCheckBox;
class QLabel;
class QTabWidget;

namespace orchard::gui {

class DisparityView;
class PairImageView;
class PolarView;

class ChainWorkbench : public AnnotatedWorkbench {
  Q_OBJECT

 public:
  ChainWorkbench();
  ~ChainWorkbench() override;
  QString title() const override { return tr("Trunks from a stereo pair (matcher, cloud, shadows)"); }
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
  ChainRunner& runner() { return runner_; }
  ChainSnapshotPtr lastSnapshot() const { return snapshot_; }
  QWidget* imageView() const;
  DisparityView* disparityView() const { return disparity_; }
  PolarView* polarView() const { return polar_; }

 private:
  void showRun(ChainSnapshotPtr snapshot);
  void showTruth();
  void showDisparity();
  std::optional<orchard::Evaluation> evaluateOpenFrame() const override;
  void addFigures(orchard::MetricsExport& m, const QString& reportPath) override;
  bool hasRun() const override { return snapshot_ != nullptr; }
  bool eventFilter(QObject* watched, QEvent* event) override;

  ChainRunner runner_;
  ChainSnapshotPtr snapshot_;
  QWidget* views_ = nullptr;
  PairImageView* image_ = nullptr;
  DisparityView* disparity_ = nullptr;
  QCheckBox* errorMap_ = nullptr;
  PolarView* polar_ = nullptr;
  QLabel* status_ = nullptr;
  QTabWidget* details_ = nullptr;
  bool haveFrame_ = false;
};

}  // namespace orchard::gui
