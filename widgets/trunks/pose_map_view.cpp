#include "trunks/pose_map_view.h"
#include "common/view_pen.h"

#include <QGraphicsEllipseItem>
#include <QGraphicsPixmapItem>
#include <QMouseEvent>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/height_image.h"
#include "common/view_legend.h"

namespace orchard::gui {

namespace {

const QColor kTree(40, 140, 255), kSensor(255, 220, 0);
constexpr int kMaxImageSide = 1000;  // px of the height image's long side

}  // namespace

PoseMapView::PoseMapView(QWidget* parent) : QGraphicsView(parent), scene_(new QGraphicsScene(this)) {
  setScene(scene_);
  setBackgroundBrush(QColor(20, 20, 20));
  setRenderHint(QPainter::Antialiasing, true);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setMinimumSize(320, 260);
  setCursor(Qt::CrossCursor);
}

void PoseMapView::setScan(std::shared_ptr<const orchard::PointCloud> scan, const std::optional<orchard::FrameTruth>& treeMap) {
  scene_->clear();
  sensorItems_.clear();  // deleted by clear()
  bounds_ = {};
  hasTreeMap_ = false;
  if (!scan) return;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  std::vector<float> heights;
  for (const auto& p : scan->points) {
    if (!p.allFinite()) continue;
    x0 = std::min(x0, double(p.x()));
    x1 = std::max(x1, double(p.x()));
    y0 = std::min(y0, double(p.y()));
    y1 = std::max(y1, double(p.y()));
    heights.push_back(p.z());
  }
  if (heights.empty()) return;
  bounds_ = QRectF(x0, y0, std::max(x1 - x0, 0.1), std::max(y1 - y0, 0.1));
  // Colours from the scan's low (ground) to 10 m above it.
  const auto low = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 50);
  std::nth_element(heights.begin(), low, heights.end());
  const double ground = *low;
  cell_ = std::max(0.02, std::max(bounds_.width(), bounds_.height()) / kMaxImageSide);
  const int w = static_cast<int>(bounds_.width() / cell_) + 1, h = static_cast<int>(bounds_.height() / cell_) + 1;
  std::vector<float> top(static_cast<std::size_t>(w) * h, std::nanf(""));
  for (const auto& p : scan->points) {
    if (!p.allFinite()) continue;
    const int c = static_cast<int>((p.x() - x0) / cell_), r = static_cast<int>((y1 - p.y()) / cell_);
    keepHighest(top[static_cast<std::size_t>(std::clamp(r, 0, h - 1)) * w + std::clamp(c, 0, w - 1)], p.z());
  }
  auto* item = scene_->addPixmap(QPixmap::fromImage(heightImage(top, w, h, ground, 10.0)));
  item->setTransform(QTransform::fromScale(cell_, cell_));
  item->setPos(sceneAt(x0, y1));
  if (treeMap)
    for (const auto& t : treeMap->trunks) {
      const double r = std::max(0.15, t.diameter / 2);
      const QPointF c = sceneAt(t.x, t.y);
      auto* e = scene_->addEllipse(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), cosmeticPen(kTree, 2));
      e->setToolTip(tr("Tree x %1 m, y %2 m, diameter %3 m").arg(t.x, 0, 'f', 2).arg(t.y, 0, 'f', 2).arg(t.diameter, 0, 'f', 2));
      hasTreeMap_ = true;
    }
  // Room around the scan to stand outside it and look in.
  scene_->setSceneRect(QRectF(sceneAt(x0, y1), sceneAt(x1, y0)).adjusted(-10, -10, 10, 10));
  userZoomed_ = false;
  fitInView(scene_->sceneRect(), Qt::KeepAspectRatio);
  drawSensor();
}

void PoseMapView::setSensor(double x, double y, double yawDeg, double hfovDeg, double range) {
  x_ = x;
  y_ = y;
  yawDeg_ = yawDeg;
  hfovDeg_ = hfovDeg;
  range_ = range;
  drawSensor();
}

// The field of view as a wedge to the sensor's range, and the sensor as a dot
// with its heading.
void PoseMapView::drawSensor() {
  qDeleteAll(sensorItems_);
  sensorItems_.clear();
  if (bounds_.isNull()) return;
  const QPointF c = sceneAt(x_, y_);
  QPainterPath wedge;
  wedge.moveTo(c);
  const QRectF arc(c.x() - range_, c.y() - range_, 2 * range_, 2 * range_);
  wedge.arcTo(arc, yawDeg_ - hfovDeg_ / 2, hfovDeg_);  // Qt: degrees counter-clockwise, y up on screen
  wedge.closeSubpath();
  auto* fov = scene_->addPath(wedge, cosmeticPen(kSensor, 1.5), QColor(255, 220, 0, 40));
  const double yaw = yawDeg_ * M_PI / 180;
  auto* heading = scene_->addLine(QLineF(c, sceneAt(x_ + 1.5 * std::cos(yaw), y_ + 1.5 * std::sin(yaw))), cosmeticPen(kSensor, 3));
  auto* dot = scene_->addEllipse(QRectF(c.x() - 0.3, c.y() - 0.3, 0.6, 0.6), cosmeticPen(Qt::black, 1), kSensor);
  for (QGraphicsItem* i : {static_cast<QGraphicsItem*>(fov), static_cast<QGraphicsItem*>(heading), static_cast<QGraphicsItem*>(dot)}) {
    i->setZValue(5);
    sensorItems_ << i;
  }
}

void PoseMapView::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || bounds_.isNull()) return QGraphicsView::mousePressEvent(e);
  const QPointF w = worldAt(mapToScene(e->position().toPoint()));
  dragging_ = true;
  x_ = w.x();
  y_ = w.y();
  drawSensor();
  emit poseEdited(x_, y_, yawDeg_);
}

void PoseMapView::mouseMoveEvent(QMouseEvent* e) {
  if (!dragging_) return QGraphicsView::mouseMoveEvent(e);
  const QPointF w = worldAt(mapToScene(e->position().toPoint()));
  if (std::hypot(w.x() - x_, w.y() - y_) < 0.2) return;  // too near to say a direction
  yawDeg_ = std::atan2(w.y() - y_, w.x() - x_) * 180 / M_PI;
  drawSensor();
  emit poseEdited(x_, y_, yawDeg_);
}

void PoseMapView::mouseReleaseEvent(QMouseEvent* e) {
  dragging_ = false;
  QGraphicsView::mouseReleaseEvent(e);
}

void PoseMapView::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  scale(f, f);
  userZoomed_ = true;
  e->accept();
}

void PoseMapView::resizeEvent(QResizeEvent* e) {
  QGraphicsView::resizeEvent(e);
  if (!userZoomed_ && !bounds_.isNull()) fitInView(scene_->sceneRect(), Qt::KeepAspectRatio);
}

void PoseMapView::drawForeground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawForeground(painter, rect);
  if (bounds_.isNull()) return;
  ViewLegend l;
  l.title = tr("The scan from above, highest point per %1 cm").arg(cell_ * 100, 0, 'f', 0);
  if (hasTreeMap_) l.entries.push_back({kTree, tr("tree map (the scan's sidecar)"), true});
  l.entries.push_back({kSensor, tr("sensor and its field of view"), true});
  l.scales.push_back({transform().m11(), QStringLiteral("m"), false});
  painter->save();
  painter->resetTransform();
  drawViewLegend(*painter, viewport()->rect(), l);
  painter->restore();
}

}  // namespace orchard::gui
