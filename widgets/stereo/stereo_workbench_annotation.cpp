// The stereo workbench's mask annotation (each gesture one undoable edit),
// its menus and its view state.
#include <QAction>
#include <QActionGroup>
#include <QInputDialog>
#include <QMenu>
#include <QTabWidget>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "common/workbench_actions.h"
#include "stereo/disparity_view.h"
#include "stereo/mask_edits.h"
#include "stereo/stereo_image_view.h"
#include "stereo/stereo_workbench.h"

namespace orchard::gui {

namespace st = orchard::stereo;

namespace {

std::vector<cv::Point> points(const QVector<QPoint>& path) {
  std::vector<cv::Point> out;
  for (const QPoint& p : path) out.emplace_back(p.x(), p.y());
  return out;
}

const char* sideText(int side) { return side == 0 ? "left" : "right"; }

}  // namespace

cv::Mat StereoWorkbench::editableMask(int side) const {
  if (!input_) return {};
  return st::maskOrEmpty(truthMask(side), input_->left.size());
}

bool StereoWorkbench::editMask(int side, const cv::Mat& mask, const QString& what) {
  if (mask.empty()) return false;
  orchard::FrameTruth t = doc_->truth();
  (side == 0 ? t.stereo.left : t.stereo.right) = mask;
  if (t == doc_->truth()) return false;  // a stroke outside the image, a fill on nothing
  return doc_->replaceTruth(t, what);
}

bool StereoWorkbench::brushStroke(int side, const QVector<QPoint>& path, int radius, bool erase) {
  const cv::Mat m = editableMask(side);
  if (m.empty() || path.isEmpty()) return false;
  return editMask(side, st::paintStroke(m, points(path), radius, erase),
                  tr("%1 the %2 trunk mask").arg(erase ? tr("Erase from") : tr("Brush on")).arg(sideText(side)));
}

bool StereoWorkbench::fillPolygon(int side, const QPolygon& polygon, bool erase) {
  const cv::Mat m = editableMask(side);
  if (m.empty() || polygon.size() < 3) return false;
  return editMask(side, st::fillPolygon(m, points(QVector<QPoint>(polygon.begin(), polygon.end())), erase),
                  tr("Polygon %1 the %2 trunk mask").arg(erase ? tr("erased from") : tr("added to")).arg(sideText(side)));
}

bool StereoWorkbench::floodFill(int side, QPoint seed) {
  const cv::Mat m = editableMask(side);
  if (m.empty() || !snapshot_) return false;
  return editMask(side, st::fillFromSegmentation(m, snapshot_->seg[side].mask, {seed.x(), seed.y()}),
                  tr("Fill the %1 trunk mask from the segmentation").arg(sideText(side)));
}

bool StereoWorkbench::acceptSegmentation() {
  if (!snapshot_) return false;
  orchard::FrameTruth t = doc_->truth();
  t.stereo.left = snapshot_->seg[0].mask.clone();
  t.stereo.right = snapshot_->seg[1].mask.clone();
  return doc_->replaceTruth(t, tr("Accept the segmentation as the trunk masks"));
}

bool StereoWorkbench::clearMask(int side) {
  const cv::Mat m = editableMask(side);
  if (m.empty()) return false;
  return editMask(side, cv::Mat::zeros(m.size(), CV_8U), tr("Clear the %1 trunk mask").arg(sideText(side)));
}

bool StereoWorkbench::setTrunkDisparity(int side, double px) {
  if (!std::isfinite(px) || px < 0) return false;
  orchard::FrameTruth t = doc_->truth();
  (side == 0 ? t.stereo.leftDisparity : t.stereo.rightDisparity) = px;
  return doc_->replaceTruth(t, tr("Trunk disparity of the %1 image: %2 px").arg(sideText(side)).arg(px));
}

// The ISCC way of matching the trunk in the other image: the shift of the
// two masks' centroids, one value for the trunk in both images.
bool StereoWorkbench::disparityFromMasks() {
  const cv::Mat l = truthMask(0), r = truthMask(1);
  if (l.empty() || r.empty()) return false;
  const cv::Moments ml = cv::moments(l, true), mr = cv::moments(r, true);
  if (ml.m00 <= 0 || mr.m00 <= 0) return false;
  const double d = std::round(ml.m10 / ml.m00 - mr.m10 / mr.m00);
  if (d < 0) return false;
  orchard::FrameTruth t = doc_->truth();
  t.stereo.leftDisparity = t.stereo.rightDisparity = d;
  return doc_->replaceTruth(t, tr("Trunk disparity from the masks: %1 px").arg(d));
}

void StereoWorkbench::setTool(int tool) {
  for (StereoImageView* v : images_) v->setTool(static_cast<StereoImageView::Tool>(tool));
}

void StereoWorkbench::setBlink(bool on) {
  if (on) {
    blink_.start();
    images_[1]->hide();
  } else {
    blink_.stop();
    images_[1]->show();
    images_[0]->setSnapshot(snapshot_);
    images_[0]->setTruthMask(truthMask(0));
  }
}

void StereoWorkbench::setDemoMode(bool on) {
  if (!on) {
    for (StereoImageView* v : images_)
      for (int l = 0; l < StereoImageView::LayerCount; ++l)
        v->setLayerVisible(static_cast<StereoImageView::Layer>(l),
                           l == StereoImageView::Boxes || l == StereoImageView::Mask || l == StereoImageView::Truth ||
                               l == StereoImageView::ContinuityCut);
  }
}

// Demo mode walks through the stages, one layer at a time, then shows the
// disparity's error.
void StereoWorkbench::demoTick() {
  const StereoImageView::Layer tour[] = {StereoImageView::Valleys,     StereoImageView::Boxes,
                                         StereoImageView::BrightRemoved, StereoImageView::MadRejected,
                                         StereoImageView::Sky,         StereoImageView::ContinuityCut,
                                         StereoImageView::Mask};
  const int n = static_cast<int>(std::size(tour));
  demoStage_ = (demoStage_ + 1) % n;
  for (StereoImageView* v : images_)
    for (int l = 0; l < StereoImageView::LayerCount; ++l)
      v->setLayerVisible(static_cast<StereoImageView::Layer>(l), l == tour[demoStage_] || l == StereoImageView::Truth);
  disparityView()->setShowError(demoStage_ % 2 == 1);
}

void StereoWorkbench::populateAnnotateMenu(QMenu* menu) {
  auto* tools = new QActionGroup(menu);
  const std::pair<QString, QKeySequence> names[] = {{tr("&Inspect (click: disparity)"), QKeySequence(Qt::Key_I)},
                                                    {tr("&Brush (wheel: size)"), QKeySequence(Qt::Key_B)},
                                                    {tr("&Eraser (wheel: size)"), QKeySequence(Qt::Key_E)},
                                                    {tr("&Polygon (double-click closes, right button erases)"), QKeySequence(Qt::Key_P)},
                                                    {tr("&Fill from the segmentation"), QKeySequence(Qt::Key_L)}};
  for (int t = 0; t < 5; ++t) {
    QAction* a = menu->addAction(names[t].first, names[t].second, this, [this, t] { setTool(t); });
    a->setCheckable(true);
    a->setChecked(static_cast<int>(images_[0]->tool()) == t);
    tools->addAction(a);
  }
  menu->addSeparator();
  menu->addAction(tr("&Accept the segmentation as the trunk masks"), QKeySequence(Qt::Key_A), this,
                  [this] { acceptSegmentation(); });
  menu->addAction(tr("Clear the &left mask"), this, [this] { clearMask(0); });
  menu->addAction(tr("Clear the &right mask"), this, [this] { clearMask(1); });
  menu->addAction(tr("Trunk &disparity from the two masks"), QKeySequence(Qt::Key_D), this, [this] { disparityFromMasks(); });
  menu->addAction(tr("&Type the trunk disparity..."), this, [this] {
    bool ok = false;
    const auto& t = doc_->truth().stereo;
    const double d = QInputDialog::getDouble(nullptr, tr("Trunk disparity"), tr("Disparity of the trunk (px):"),
                                             t.leftDisparity.value_or(0), 0, 1024, 2, &ok);
    if (ok) setTrunkDisparity(0, d), setTrunkDisparity(1, d);
  });
  addSaveAndHelp(menu, tr("Images: B brush, E eraser (wheel: size), P polygon, L fill from the segmentation, "
                          "A accept the segmentation; each stroke is one undo step"));
}

void StereoWorkbench::populateViewMenu(QMenu* view) {
  QMenu* layers = view->addMenu(tr("Image &layers"));
  const QStringList names = {tr("Slices"), tr("Valleys, every kernel size"), tr("Boxes after NMS (red)"),
                             tr("Bright points removed (yellow)"), tr("MAD rejects (magenta)"),
                             tr("Sky test discards (cyan)"), tr("Vertical continuity cut (orange)"),
                             tr("Final mask (green)"), tr("Ground-truth outline (blue)")};
  for (int l = 0; l < StereoImageView::LayerCount; ++l) {
    QAction* a = layers->addAction(names.value(l));
    a->setCheckable(true);
    a->setChecked(images_[0]->layerVisible(static_cast<StereoImageView::Layer>(l)));
    connect(a, &QAction::toggled, this, [this, l](bool on) {
      for (StereoImageView* v : images_) v->setLayerVisible(static_cast<StereoImageView::Layer>(l), on);
    });
  }
  QAction* seg = view->addAction(tr("Show the &segmented image I_s"));
  seg->setCheckable(true);
  connect(seg, &QAction::toggled, this, [this](bool on) {
    for (StereoImageView* v : images_) v->setShowSegmented(on);
  });
  QAction* raw = view->addAction(tr("Show the images as &read (before rectification)"));
  raw->setCheckable(true);
  connect(raw, &QAction::toggled, this, [this](bool on) {
    for (StereoImageView* v : images_) v->setShowRaw(on);
  });
  QAction* blink = view->addAction(tr("&Blink left and right"), QKeySequence(Qt::Key_K));
  blink->setCheckable(true);
  connect(blink, &QAction::toggled, this, &StereoWorkbench::setBlink);
  addCloudViewActions(view, cloud_, this);
  view->addSeparator();
  const auto error = [this](const QString& m) { emit failed(m); };
  addSaveImageAction(view, tr("Save &left image view as PNG..."), this, [this] { return images_[0]->grab().toImage(); }, error);
  addSaveImageAction(view, tr("Save &disparity view as PNG..."), this, [this] { return disparity_->grab().toImage(); }, error);
}

nlohmann::json StereoWorkbench::viewState() const {
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < StereoImageView::LayerCount; ++l)
    layers.push_back(images_[0]->layerVisible(static_cast<StereoImageView::Layer>(l)));
  return {{"layers", layers},
          {"tool", static_cast<int>(images_[0]->tool())},
          {"brush_radius", images_[0]->brushRadius()},
          {"error_map", disparity_->showError()},
          {"lower_tab", lower_->currentIndex()},
          {"details_tab", details_->currentIndex()}};
}

void StereoWorkbench::restoreViewState(const nlohmann::json& s) {
  if (!s.is_object()) return;  // unknown or missing keys keep the current state
  if (s.contains("layers") && s["layers"].is_array())
    for (int l = 0; l < StereoImageView::LayerCount && l < static_cast<int>(s["layers"].size()); ++l)
      if (s["layers"][l].is_boolean())
        for (StereoImageView* v : images_) v->setLayerVisible(static_cast<StereoImageView::Layer>(l), s["layers"][l].get<bool>());
  if (s.contains("tool") && s["tool"].is_number_integer()) setTool(std::clamp(s["tool"].get<int>(), 0, 4));
  if (s.contains("brush_radius") && s["brush_radius"].is_number_integer())
    for (StereoImageView* v : images_) v->setBrushRadius(s["brush_radius"].get<int>());
  if (s.contains("error_map") && s["error_map"].is_boolean()) disparity_->setShowError(s["error_map"].get<bool>());
  if (s.contains("lower_tab") && s["lower_tab"].is_number_integer()) lower_->setCurrentIndex(s["lower_tab"].get<int>());
  if (s.contains("details_tab") && s["details_tab"].is_number_integer()) details_->setCurrentIndex(s["details_tab"].get<int>());
}

}  // namespace orchard::gui
