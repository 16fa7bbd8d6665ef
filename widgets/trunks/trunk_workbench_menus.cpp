// The trunk workbench's menus, exports and view state (the views and the run
// display are in trunk_workbench.cpp).
#include <QAction>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMenu>
#include <QTabWidget>
#include <nlohmann/json.hpp>

#include "common/annotation_document.h"
#include "trunks/annotation_tool.h"
#include "common/cloud_view.h"
#include "common/dataset_scorer.h"
#include "eval/metrics_export.h"
#include "trunks/trunk_eval.h"
#include "framework/errors.h"
#include "framework/provenance.h"
#include "common/param_model.h"
#include "trunks/coin_player.h"
#include "trunks/polar_view.h"
#include "trunks/selection_link.h"
#include "common/sweep_panel.h"
#include "trunks/top_down_view.h"
#include "trunks/trunk_workbench.h"
#include "trunks/trunk_batch.h"
#include "common/workbench_actions.h"

namespace orchard::gui {

void TrunkWorkbench::populateViewMenu(QMenu* view) {
  for (int level = 0; level < 4; ++level)
    view->addAction(tr("Polar image I_%1").arg(level + 1), QKeySequence(Qt::Key_1 + level), this,
                    [this, level] { if (level < polar_->levelCount()) polar_->showLevel(level); });
  view->addAction(tr("&Density map"), QKeySequence(Qt::Key_D), polar_, &PolarView::showDensity);
  view->addAction(tr("&Animate coins"), QKeySequence(Qt::Key_A), player_, &CoinPlayer::play);
  // Step through the coins one by one (for demos), or show them all again.
  view->addAction(tr("Next c&oin"), QKeySequence(Qt::Key_Period), player_, &CoinPlayer::step);
  view->addAction(tr("All coins"), QKeySequence(Qt::Key_Comma), player_, &CoinPlayer::stop);
  QMenu* speed = view->addMenu(tr("Coin animation &speed"));
  for (double s : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0})
    speed->addAction(tr("%1× (a level in %2 s)").arg(s).arg(CoinPlayer::kLevelSeconds / s), this,
                     [this, s] { player_->setSpeed(s); });
  QMenu* layers = view->addMenu(tr("Polar &layers"));
  const QStringList names = {tr("Coin starts"), tr("Drops"), tr("Entrances"), tr("Exploration"), tr("Ejected"),
                             tr("Stuck"), tr("I_1 candidates"), tr("Candidates"), tr("5 / 10 m lines"),
                             tr("Ground truth")};
  for (int l = 0; l < PolarView::LayerCount; ++l) {
    QAction* a = layers->addAction(names.value(l));
    a->setCheckable(true);
    a->setChecked(polar_->layerVisible(static_cast<PolarView::Layer>(l)));
    connect(a, &QAction::toggled, this, [this, l](bool on) { polar_->setLayerVisible(static_cast<PolarView::Layer>(l), on); });
  }
  QMenu* colour = view->addMenu(tr("3D &colour"));
  colour->addAction(tr("By &height"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Height); });
  colour->addAction(tr("By &stage (ground inliers)"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Stage); });
  colour->addAction(tr("By &RGB"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Rgb); });
  addCloudViewActions(view, cloud_, this);
  view->addSeparator();
  const auto error = [this](const QString& m) { emit failed(m); };
  addSaveImageAction(view, tr("Save &polar view as PNG..."), this, [this] { return polar_->grab().toImage(); }, error);
  addSaveImageAction(view, tr("Save &top-down view as PNG..."), this, [this] { return topDown_->grab().toImage(); }, error);
  addSaveImageAction(view, tr("Save 3D &view as PNG..."), this, [this] { return cloud_->grabImage(); }, error);
}

void TrunkWorkbench::populateAnnotateMenu(QMenu* menu) {
  // Single keys for what a reviewer does hundreds of times per frame.
  menu->addAction(tr("&Accept selected detection as ground truth"), QKeySequence(Qt::Key_G), this,
                  [this] { tool_->acceptDetection(link_->selected()); });
  menu->addAction(tr("Mark selected detection as &false positive"), QKeySequence(Qt::Key_F), this,
                  [this] { tool_->rejectDetection(link_->selected()); });
  menu->addAction(tr("&Delete selected trunk"), QKeySequence(Qt::Key_Delete), tool_, &AnnotationTool::deleteSelected);
  menu->addAction(tr("Toggle selected trunk &hidden (not visible to the sensor)"), QKeySequence(Qt::Key_H), tool_,
                  &AnnotationTool::toggleSelectedVisible);
  menu->addAction(tr("Diameter &+1 cm"), QKeySequence(Qt::Key_Plus), this, [this] { tool_->growSelected(0.01); });
  menu->addAction(tr("Diameter &-1 cm"), QKeySequence(Qt::Key_Minus), this, [this] { tool_->growSelected(-0.01); });
  menu->addAction(tr("Accept all &accepted detections"), QKeySequence(Qt::CTRL | Qt::Key_G), this, [this] {
    if (!snapshot_) return;
    orchard::FrameTruth t = doc_->truth();
    for (const auto& d : snapshot_->selection.detections)
      if (d.accepted && doc_->trunkAt(d.x, d.y, 0.3) < 0)
        t.trunks.push_back({d.x, d.y, d.diameter > 0 ? d.diameter : tool_->defaultDiameter(), true});
    doc_->replaceTruth(t, tr("Accept all accepted detections"));
  });
  menu->addSeparator();
  menu->addAction(tr("&View the cloud as a sensor… (re-observe a plot scan from a pose)"), this,
                  [this] { openReobserveDialog(); });
  addSaveAndHelp(menu, tr("Double-click: add a trunk, or accept the detection there; drag a trunk to move it; "
                          "Shift+click in 3D: add a trunk"));
}

void TrunkWorkbench::addFigures(orchard::MetricsExport& m, const QString& path) {
  addFigure(m, path, tr("Polar image with coins, candidates and ground truth"), "_polar.png", renderScene(polar_));
  addFigure(m, path, tr("Top-down view with detections and ground truth"), "_topdown.png", renderScene(topDown_, {1600, 1000}, TopDownView::homeRect()));
  if (!cloud_->isPlaceholder()) addFigure(m, path, tr("3D view"), "_3d.png", cloud_->grabImage());
}

nlohmann::json TrunkWorkbench::viewState() const {
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < PolarView::LayerCount; ++l) layers.push_back(polar_->layerVisible(static_cast<PolarView::Layer>(l)));
  return {{"polar_level", polar_->level()},
          {"density", polar_->showingDensity()},
          {"layers", layers},
          {"view_tab", views2d_->currentIndex()},
          {"details_tab", details_->currentIndex()}};
}

void TrunkWorkbench::restoreViewState(const nlohmann::json& s) {
  // Unknown or missing keys keep the current state: a session from another
  // version still opens.
  if (s.contains("layers") && s["layers"].is_array())
    for (int l = 0; l < PolarView::LayerCount && l < static_cast<int>(s["layers"].size()); ++l)
      if (s["layers"][l].is_boolean()) polar_->setLayerVisible(static_cast<PolarView::Layer>(l), s["layers"][l].get<bool>());
  if (s.value("density", false)) polar_->showDensity();
  else if (s.contains("polar_level") && s["polar_level"].is_number_integer()) polar_->showLevel(s["polar_level"].get<int>());
  if (s.contains("view_tab") && s["view_tab"].is_number_integer()) views2d_->setCurrentIndex(s["view_tab"].get<int>());
  if (s.contains("details_tab") && s["details_tab"].is_number_integer()) details_->setCurrentIndex(s["details_tab"].get<int>());
}

}  // namespace orchard::gui
