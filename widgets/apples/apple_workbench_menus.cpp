// The apple workbench's menus, exports and view state (the views, the run
// display and the annotation edits are in apple_workbench.cpp).
#include <QAction>
#include <QFileInfo>
#include <QMenu>
#include <QSignalBlocker>
#include <QTabWidget>
#include <nlohmann/json.hpp>

#include "common/annotation_document.h"
#include "apples/apple_image_view.h"
#include "apples/apple_workbench.h"
#include "common/cloud_view.h"
#include "eval/metrics_export.h"
#include "framework/errors.h"
#include "common/param_model.h"
#include "common/workbench_actions.h"

namespace orchard::gui {

void AppleWorkbench::populateViewMenu(QMenu* view) {
  QMenu* layers = view->addMenu(tr("Image &layers"));
  const QStringList names = {tr("Distance filter (P_d, blue)"), tr("Colour filter (P_r, magenta)"),
                             tr("Hough circles (yellow)"),       tr("Detected apples (green)"),
                             tr("Ground truth (blue)"),          tr("Rejected detections (red)")};
  for (int l = 0; l < AppleImageView::LayerCount; ++l) {
    QAction* a = layers->addAction(names.value(l));
    a->setCheckable(true);
    a->setChecked(image_->layerVisible(static_cast<AppleImageView::Layer>(l)));
    connect(a, &QAction::toggled, this, [this, l](bool on) { image_->setLayerVisible(static_cast<AppleImageView::Layer>(l), on); });
  }
  view->addAction(tr("&Fit image"), QKeySequence(Qt::Key_0), image_, &AppleImageView::fitImage);
  view->addAction(tr("Zoom &in"), QKeySequence::ZoomIn, this, [this] { image_->zoomBy(1.25); });
  view->addAction(tr("Zoom &out"), QKeySequence::ZoomOut, this, [this] { image_->zoomBy(0.8); });
  QMenu* colour = view->addMenu(tr("3D &colour"));
  colour->addAction(tr("By &stage (all, P_d, P_r, clusters)"), this, [this] { setStageColours(true); });
  colour->addAction(tr("By &RGB"), this, [this] { setStageColours(false); });
  addCloudViewActions(view, cloud_, this);
  view->addSeparator();
  const auto error = [this](const QString& m) { emit failed(m); };
  addSaveImageAction(view, tr("Save &image view as PNG..."), this, [this] { return image_->grab().toImage(); }, error);
  addSaveImageAction(view, tr("Save 3D &view as PNG..."), this, [this] { return cloud_->grabImage(); }, error);
}

void AppleWorkbench::populateAnnotateMenu(QMenu* menu) {
  // Single keys for what a reviewer does hundreds of times per frame, as in
  // the trunk workbench.
  menu->addAction(tr("&Accept selected detection as ground truth"), QKeySequence(Qt::Key_G), this,
                  [this] { acceptSelectedDetection(); });
  menu->addAction(tr("Mark selected detection as &false positive"), QKeySequence(Qt::Key_F), this,
                  [this] { rejectSelectedDetection(); });
  menu->addAction(tr("&Delete selected apple"), QKeySequence(Qt::Key_Delete), this, [this] { deleteSelectedApple(); });
  menu->addAction(tr("Diameter &+1 mm"), QKeySequence(Qt::Key_Plus), this, [this] { growSelectedApple(0.001); });
  menu->addAction(tr("Diameter &-1 mm"), QKeySequence(Qt::Key_Minus), this, [this] { growSelectedApple(-0.001); });
  menu->addAction(tr("Diameter +5 mm"), QKeySequence(Qt::Key_BracketRight), this, [this] { growSelectedApple(0.005); });
  menu->addAction(tr("Diameter -5 mm"), QKeySequence(Qt::Key_BracketLeft), this, [this] { growSelectedApple(-0.005); });
  QMenu* diameters = menu->addMenu(tr("Diameter of &new apples"));
  for (int mm : {60, 65, 70, 75, 80, 85, 90}) {
    QAction* a = diameters->addAction(tr("%1 mm").arg(mm), this, [this, mm] { setDefaultDiameter(mm / 1000.0); });
    a->setCheckable(true);
    a->setChecked(std::abs(defaultDiameter_ * 1000 - mm) < 0.5);
    connect(a, &QAction::triggered, diameters, [diameters, a] {
      for (QAction* other : diameters->actions()) other->setChecked(other == a);
    });
  }
  QAction* exhaustive = menu->addAction(tr("Ground truth labels &every fruit (FPR defined)"));
  exhaustive->setCheckable(true);
  // The flag is part of the frame's ground truth (its sidecar), so the check
  // box follows the document: undo, frame changes, GRAP imports.
  exhaustive->setChecked(doc_->truth().exhaustive);
  connect(exhaustive, &QAction::toggled, this, &AppleWorkbench::setTruthExhaustive);
  connect(doc_, &AnnotationDocument::changed, exhaustive, [this, exhaustive] {
    const QSignalBlocker quiet(exhaustive);
    exhaustive->setChecked(doc_->truth().exhaustive);
  });
  menu->addAction(tr("Accept all &detections"), QKeySequence(Qt::CTRL | Qt::Key_G), this, [this] {
    if (!snapshot_) return;
    orchard::FrameTruth t = doc_->truth();
    for (const auto& d : snapshot_->apples) {
      bool known = false;  // an apple already there (within half the smaller diameter)
      for (const auto& a : t.apples) known |= (a.centre - d.centre).norm() < 0.5 * std::min(a.diameter, d.diameter);
      if (!known) {
        AppleTruth a;
        a.centre = d.centre;
        a.diameter = d.diameter;
        t.apples.push_back(a);
      }
    }
    doc_->replaceTruth(t, tr("Accept all apple detections"));
  });
  addSaveAndHelp(menu, tr("Image: double-click a fruit to add an apple (centre from the depth); click an apple or a "
                          "detection to select it; drag to pan, wheel to zoom"));
}

void AppleWorkbench::addFigures(orchard::MetricsExport& m, const QString& path) {
  addFigure(m, path, tr("Colour image with filtered pixels, Hough circles, detections (green) and ground truth (blue)"),
            "_image.png", image_->grab().toImage());
  if (!cloud_->isPlaceholder())
    addFigure(m, path, tr("3D view coloured by stage with the fitted spheres"), "_3d.png", cloud_->grabImage());
}

nlohmann::json AppleWorkbench::viewState() const {
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < AppleImageView::LayerCount; ++l) layers.push_back(image_->layerVisible(static_cast<AppleImageView::Layer>(l)));
  return {{"layers", layers},
          {"zoom", image_->zoom()},
          {"stage_colours", stageColours_},
          {"default_diameter", defaultDiameter_},
          {"details_tab", details_->currentIndex()}};
}

void AppleWorkbench::restoreViewState(const nlohmann::json& s) {
  // Unknown or missing keys keep the current state: a session from another
  // version still opens.
  if (!s.is_object()) return;
  if (s.contains("layers") && s["layers"].is_array())
    for (int l = 0; l < AppleImageView::LayerCount && l < static_cast<int>(s["layers"].size()); ++l)
      if (s["layers"][l].is_boolean()) image_->setLayerVisible(static_cast<AppleImageView::Layer>(l), s["layers"][l].get<bool>());
  if (s.contains("zoom") && s["zoom"].is_number()) image_->setZoom(s["zoom"].get<double>());
  if (s.contains("stage_colours") && s["stage_colours"].is_boolean()) setStageColours(s["stage_colours"].get<bool>());
  if (s.contains("default_diameter") && s["default_diameter"].is_number()) setDefaultDiameter(s["default_diameter"].get<double>());
  if (s.contains("details_tab") && s["details_tab"].is_number_integer()) details_->setCurrentIndex(s["details_tab"].get<int>());
}

}  // namespace orchard::gui
