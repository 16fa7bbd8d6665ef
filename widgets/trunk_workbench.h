#pragma once
// The trunk pipeline in the workbench: polar view and 3D view side by side,
// the detections table below, one selection shared by the three, and the
// pipeline re-run in a worker thread on every parameter change.
#include "pipeline_runner.h"
#include "workbench.h"

namespace orchard::gui {

class CloudView;
class DetectionTable;
class PolarView;

class TrunkWorkbench : public PipelineWorkbench {
  Q_OBJECT

 public:
  TrunkWorkbench();
  ~TrunkWorkbench() override;
  QString name() const override { return "trunks"; }
  QString title() const override { return tr("Trunks from shadows (Durand-Petiteville et al., RA-L 2018)"); }
  ParamModel* model() override { return model_; }
  std::vector<ParamGroup> paramGroups() const override;
  QWidget* mainView() override { return views_; }
  QWidget* detailView() override;
  void populateViewMenu(QMenu* menu) override;
  LoadedFrame demoFrame() override;
  void setFrame(const LoadedFrame& frame) override;
  void setDemoMode(bool on) override;
  void demoTick() override;

  // For tests and screenshots.
  PolarView* polarView() const { return polar_; }
  CloudView* cloudView() const { return cloud_; }
  DetectionTable* table() const { return table_; }
  TrunkRunner& runner() { return runner_; }

 private:
  void showRun(TrunkSnapshotPtr snapshot, const orchard::RunReport& report);

  ParamModel* model_ = nullptr;
  TrunkRunner runner_;
  QWidget* views_ = nullptr;  // owns polar_ and cloud_ (a splitter)
  PolarView* polar_ = nullptr;
  CloudView* cloud_ = nullptr;
  DetectionTable* table_ = nullptr;
  bool fitted_ = false;
};

}  // namespace orchard::gui
