#include "trunks/trunk_workbench.h"
#include "common/view_policy.h"
#include "trunks/coin_player.h"

#include <QFileInfo>
#include <QSplitter>
#include <QTabWidget>
#include <QUndoView>
#include <QVBoxLayout>

#include "common/annotation_document.h"
#include "trunks/annotation_tool.h"
#include "common/cloud_view.h"
#include "trunks/trunk_cloud.h"
#include "common/metrics_panel.h"
#include "trunks/detection_table.h"
#include "common/param_model.h"
#include "trunks/polar_view.h"
#include "trunks/selection_link.h"
#include "trunks/top_down_view.h"
#include "synth/orchard_scene.h"
#include "registry/pipelines.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::gui {

TrunkWorkbench::TrunkWorkbench() : AnnotatedWorkbench(orchard::pipelineById("trunks")) {
  tool_ = new AnnotationTool(doc_, this);
  polar_ = new PolarView;
  topDown_ = new TopDownView;
  cloud_ = new CloudView;
  table_ = new DetectionTable;
  views2d_ = new QTabWidget;
  // The polar page: the coin player's controls over the image.
  auto* polarPage = new QWidget;
  auto* polarColumn = new QVBoxLayout(polarPage);
  polarColumn->setContentsMargins(0, 0, 0, 0);
  polarColumn->setSpacing(0);
  player_ = new CoinPlayer(polar_, polarPage);
  polarColumn->addWidget(player_);
  polarColumn->addWidget(polar_, 1);
  views2d_->addTab(polarPage, tr("Polar images"));
  views2d_->addTab(topDown_, tr("Top-down"));
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(views2d_);
  split->addWidget(cloud_);
  split->setSizes({900, 600});  // the polar image is wide: bearing x range
  views_ = new QWidget;
  auto* column = new QVBoxLayout(views_);
  column->setContentsMargins(0, 0, 0, 0);
  column->setSpacing(0);
  column->addWidget(makeViewBar());
  column->addWidget(split, 1);
  details_ = new QTabWidget;
  details_->addTab(table_->page(), tr("Detections"));
  auto* history = new QUndoView(&undo_);
  history->setEmptyLabel(tr("<opened>"));
  details_->addTab(history, tr("History"));
  wireScoring(details_, 1);
  link_ = new SelectionLink(polar_, table_, cloud_, this);  // one selection across the three views
  connect(link_, &SelectionLink::selectionChanged, topDown_, &TopDownView::highlightDetection);
  connect(table_, &DetectionTable::truthSelected, this, [this](int i) {  // a missed-truth row
    tool_->selectTruth(i);
    if (i >= 0 && i < static_cast<int>(doc_->truth().trunks.size())) {
      const auto& t = doc_->truth().trunks[static_cast<std::size_t>(i)];
      polar_->centreOnGround(t.x, t.y);
      topDown_->centreOnGround(t.x, t.y);
    }
  });

  // Annotation: the same gestures in the polar, top-down and 3D views.
  polar_->setAnnotationTool(tool_);
  topDown_->setAnnotationTool(tool_);
  connect(cloud_, &CloudView::annotateAt, tool_, &AnnotationTool::addAt);
  connect(doc_, &AnnotationDocument::changed, this, &TrunkWorkbench::showTruth);
  connect(tool_, &AnnotationTool::selectionChanged, this, [this](int i) {
    polar_->setSelectedTruth(i);
    topDown_->setSelectedTruth(i);
  });

  // Parameter edits re-run (debounced) from the stage that owns the key.
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(&runner_, &TrunkRunner::finished, this, &TrunkWorkbench::showRun);
  connect(&runner_, &TrunkRunner::failed, this, &TrunkWorkbench::failed);
}

// The views are handed to the window, which parents (and deletes) them; the
// ones it did not take are ours.
TrunkWorkbench::~TrunkWorkbench() {
  if (!views_->parent()) delete views_;
  if (!details_->parent()) delete details_;
}

QWidget* TrunkWorkbench::detailView() { return details_; }

LoadedFrame TrunkWorkbench::demoFrame() {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.cameraYawDeg = 35;
  SyntheticFrame f = renderOrchard(o);
  LoadedFrame frame;
  frame.path = tr("built-in synthetic plum orchard (winter)");
  frame.truth = f.truth;
  frame.cloud = std::make_shared<const PointCloud>(std::move(f.cloud));
  return frame;
}

void TrunkWorkbench::setFrame(const LoadedFrame& f) {
  tool_->selectTruth(-1);
  metricsPanel()->resetFrameBaseline();
  openAnnotations(f);  // commits the previous frame
  checkViewpointOf(f);
  if (!keepViewsAcrossFrames()) fitted_ = false;  // the polar image is fitted to the new frame
  runner_.setFrame(f.cloud);
  runner_.runNow(model_->params());
}



void TrunkWorkbench::showTruth() {
  const orchard::FrameTruth& t = doc_->truth();
  polar_->setGroundTruth(t);
  topDown_->setGroundTruth(t);
  cloud_->setGroundTruth(t);
}

void TrunkWorkbench::setDemoMode(bool on) {
  player_->setSpeed(1);  // a level in CoinPlayer::kLevelSeconds: within one demo frame
  if (on) player_->play();
  else player_->stop();
}

void TrunkWorkbench::demoTick() { player_->play(); }

void TrunkWorkbench::showRun(TrunkSnapshotPtr s, const orchard::RunReport& report) {
  // The 3D cloud is transformed and uploaded again only when what it shows
  // changed: the frame, the ground plane (stage 2) or XYZ_P (stage 3). A change
  // in stages 4-6 moves detections only (777,600 points took most of a T_O
  // change's repaint).
  const TrunkSnapshotPtr shown = snapshot_;
  const bool cloudChanged = !shown || shown->cloud != s->cloud ||
                            !(shown->groundFromInput.matrix() == s->groundFromInput.matrix()) ||
                            shown->groundIndices != s->groundIndices;
  snapshot_ = s;
  tool_->setDetections(s->selection.detections);
  polar_->setSnapshot(s);
  topDown_->setSnapshot(s);
  if (!fitted_) {
    if (!levelChosen_) polar_->showLevel(polar_->levelCount() - 1);  // I_N: where the candidates are
    levelChosen_ = true;  // from now on the user's
    polar_->fitImage();
    fitted_ = true;
  }
  if (cloudChanged) cloud_->setCloud(*s->cloud, s->groundFromInput, s->groundIndices);
  cloud_->setDetections(trunkMarks(s->selection.detections));
  table_->setDetections(s->selection.detections);
  scoreFrame();
  // Like the paper's Table III: each stage's time, then the counts.
  QStringList parts;
  int trees = 0;
  for (const auto& d : s->selection.detections) trees += d.accepted;
  for (const auto& st : report.stages)
    parts << QString("%1 %2 ms%3").arg(QString::fromStdString(st.id)).arg(st.ms, 0, 'f', 1).arg(st.reused ? "*" : "");
  emit runFinished(tr("%1 | total %2 ms | ground %3 | candidates %4 | trees %5  (* cached)")
                       .arg(parts.join("  "))
                       .arg(report.totalMs(), 0, 'f', 1)
                       .arg(s->groundIndices.size())
                       .arg(s->selection.detections.size())
                       .arg(trees));
}

}  // namespace orchard::gui
