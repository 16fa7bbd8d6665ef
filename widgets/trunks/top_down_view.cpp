#include "trunks/top_down_view.h"
#include "common/height_image.h"
#include "common/view_pen.h"
#include "common/view_legend.h"

#include <QGraphicsEllipseItem>
#include <QGraphicsPixmapItem>
#include <QGraphicsScene>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "trunks/annotation_tool.h"
#include "trunks/rejection_text.h"

namespace orchard::gui {
namespace {

constexpr double kCell = 0.05;        // m per pixel of the point image
constexpr double kExtent = 25.0;      // m drawn ahead and to each side
constexpr double kMinDrawn = 0.12;    // m: smallest circle drawn, to stay visible
const QColor kTruth(0, 120, 255), kTruthHidden(0, 40, 120), kSelected(255, 240, 60);
const QColor kAccepted(0, 200, 0), kRejected(230, 0, 0);
constexpr int kOverlay = 1;  // data(0) of items redrawn when the truth changes

}  // namespace

TopDownView::TopDownView(QWidget* parent) : QGraphicsView(parent), scene_(new QGraphicsScene(this)) {
  setScene(scene_);
  setDragMode(QGraphicsView::ScrollHandDrag);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setBackgroundBrush(QColor(20, 20, 20));
  setRenderHint(QPainter::Antialiasing, true);
}

void TopDownView::setSnapshot(TrunkSnapshotPtr snapshot) {
  snapshot_ = std::move(snapshot);
  rebuild();
}

void TopDownView::setGroundTruth(const orchard::FrameTruth& truth) {
  truth_ = truth;
  for (QGraphicsItem* item : scene_->items())
    if (item->data(0).toInt() == kOverlay) {
      scene_->removeItem(item);
      delete item;
    }
  addTruth();
}

void TopDownView::setAnnotationTool(AnnotationTool* tool) {
  if (!tool) return;
  tool->attach(viewport(), {[this](QPoint p) { return groundAt(mapToScene(p)); },
                            [this](QPoint p) { return toleranceAt(p); }});
}

void TopDownView::setSelectedTruth(int index) {
  selectedTruth_ = index;
  if (truth_) setGroundTruth(*truth_);
}

void TopDownView::highlightDetection(int index) {
  if (index == highlighted_) return;
  highlighted_ = index;
  rebuild();
}

void TopDownView::centreOnGround(double x, double y) { centerOn(sceneAt(x, y)); }

void TopDownView::rebuild() {
  scene_->clear();
  hasImage_ = false;
  addPoints();
  addDetections();
  // Range rings at 5 and 10 m: the bands of the evaluation.
  for (double r : {5.0, 10.0}) {
    auto* ring = scene_->addEllipse(QRectF(-r, -r, 2 * r, 2 * r), cosmeticPen(QColor(120, 120, 120), 1));
    ring->setZValue(1);
    ring->setAcceptedMouseButtons(Qt::NoButton);
  }
  addTruth();
  if (!fitted_ && hasImage_) {
    fitInView(homeRect(), Qt::KeepAspectRatio);
    fitted_ = true;
  }
}

void TopDownView::addPoints() {
  if (!snapshot_ || !snapshot_->cloud) return;
  // The point image depends on the cloud and the ground plane only: a re-run
  // of stages 3-6 (most slider moves) reuses it instead of binning every point.
  if (pointImage_.isNull() || imageCloud_ != snapshot_->cloud ||
      !(imageFrom_ == snapshot_->groundFromInput.matrix())) {
    pointImage_ = pointImage();
    ++pointImagesMade_;
    imageCloud_ = snapshot_->cloud;
    imageFrom_ = snapshot_->groundFromInput.matrix();
  }
  auto* item = scene_->addPixmap(pointImage_);
  item->setTransform(QTransform::fromScale(kCell, kCell));
  item->setPos(-kExtent, -kExtent);
  item->setZValue(0);
  hasImage_ = true;
}

QPixmap TopDownView::pointImage() const {
  const int w = static_cast<int>(2 * kExtent / kCell), h = static_cast<int>(kExtent / kCell) + 20;
  // Highest point per cell (above the ground): trunks and canopy stand out
  // against the ground, which is what an annotator looks for.
  std::vector<float> top(static_cast<std::size_t>(w) * h, std::nanf(""));
  for (const auto& p : snapshot_->cloud->points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f g = snapshot_->groundFromInput * p;
    const QPointF s = sceneAt(g.x(), g.y());
    const int c = static_cast<int>((s.x() + kExtent) / kCell), r = static_cast<int>((s.y() + kExtent) / kCell);
    if (c < 0 || c >= w || r < 0 || r >= h) continue;
    keepHighest(top[static_cast<std::size_t>(r) * w + c], std::min(g.z(), 3.0f));
  }
  // From 0.2 m below the ground plane (its noise) to 2.3 m above it.
  return QPixmap::fromImage(heightImage(top, w, h, -0.2, 2.5));
}

void TopDownView::addDetections() {
  if (!snapshot_) return;
  const auto& dets = snapshot_->selection.detections;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    const auto& d = dets[i];
    const double r = std::max(kMinDrawn, d.diameter) / 2;
    const QPointF c = sceneAt(d.x, d.y);
    const bool hl = static_cast<int>(i) == highlighted_;
    auto* item = scene_->addEllipse(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r),
                                    cosmeticPen(d.accepted ? kAccepted : kRejected, hl ? 4 : 1.5));
    item->setToolTip(tr("Detection %1: x %2 m, y %3 m, diameter %4 m, S_O %5%6")
                         .arg(i + 1)
                         .arg(d.x, 0, 'f', 2)
                         .arg(d.y, 0, 'f', 2)
                         .arg(d.diameter, 0, 'f', 2)
                         .arg(d.score, 0, 'f', 0)
                         .arg(d.accepted ? tr(" (accepted)") : tr(" (rejected)"))
                         .append(rejectionLine(d)));
    item->setZValue(2);
  }
}

void TopDownView::addTruth() {
  truthItems_ = 0;
  if (!truth_) return;
  for (std::size_t i = 0; i < truth_->trunks.size(); ++i) {
    const auto& t = truth_->trunks[i];
    const double r = std::max(kMinDrawn, t.diameter) / 2 + 0.04;  // just outside a detection of the same size
    const QPointF c = sceneAt(t.x, t.y);
    const bool sel = static_cast<int>(i) == selectedTruth_;
    auto* item = scene_->addEllipse(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r),
                                    cosmeticPen(sel ? kSelected : t.visible ? kTruth : kTruthHidden, sel ? 3.5 : 2));
    item->setToolTip(tr("Ground truth %1: x %2 m, y %3 m, diameter %4 m")
                         .arg(i + 1)
                         .arg(t.x, 0, 'f', 2)
                         .arg(t.y, 0, 'f', 2)
                         .arg(t.diameter, 0, 'f', 3));
    item->setData(0, kOverlay);
    item->setZValue(3);
    item->setAcceptedMouseButtons(Qt::NoButton);
    ++truthItems_;
  }
  for (const auto& mark : truth_->rejected) {
    const QPointF c = sceneAt(mark.position.x(), mark.position.y());
    constexpr double k = 0.12;
    for (const auto& [a, b] : {std::pair{QPointF(-k, -k), QPointF(k, k)}, std::pair{QPointF(-k, k), QPointF(k, -k)}}) {
      auto* line = scene_->addLine(QLineF(c + a, c + b), cosmeticPen(QColor(255, 60, 60), 2));
      line->setData(0, kOverlay);
      line->setZValue(3);
      line->setAcceptedMouseButtons(Qt::NoButton);
    }
    ++truthItems_;
  }
}

double TopDownView::toleranceAt(QPoint viewPos) const {
  const QPointF a = mapToScene(viewPos), b = mapToScene(viewPos + QPoint(8, 0));
  return std::max(0.1, std::hypot(b.x() - a.x(), b.y() - a.y()));
}

void TopDownView::drawForeground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawForeground(painter, rect);
  if (!hasImage_) return;
  ViewLegend legend;
  legend.title = tr("Top-down: highest point per %1 cm cell, sensor at the bottom, 5 and 10 m rings").arg(kCell * 100);
  legend.entries = {{kAccepted, tr("tree"), true}, {kRejected, tr("rejected candidate"), true}};
  if (truth_) legend.entries.push_back({kTruth, tr("ground truth"), true});
  legend.scales.push_back({transform().m11(), QStringLiteral("m"), false});  // scene units are metres
  painter->save();
  painter->resetTransform();
  drawViewLegend(*painter, viewport()->rect(), legend);
  painter->restore();
}

void TopDownView::wheelEvent(QWheelEvent* event) {
  const double f = std::pow(1.0015, event->angleDelta().y());
  const double next = std::clamp(transform().m11() * f, 2.0, 2000.0);
  scale(next / transform().m11(), next / transform().m11());
  event->accept();
}

}  // namespace orchard::gui
