#include "apples/apple_image_view.h"
#include "common/view_pen.h"

#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsPixmapItem>
#include <QGraphicsRectItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QMouseEvent>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "common/view_legend.h"

namespace orchard::gui {
namespace {

const QColor kGreen(40, 230, 70), kRed(255, 40, 40), kYellow(255, 230, 0), kTruth(40, 140, 255), kBall(170, 170, 170),
    kHough(255, 210, 0);
const QColor kDistanceTint(60, 140, 255, 70), kColourTint(255, 0, 200, 110);  // P_d, P_r over the image
constexpr double kRejectedMatch = 0.01;  // m: a rejection mark this close names the detection

QPainterPath cross(QPointF c, double r) {
  QPainterPath p;
  p.moveTo(c + QPointF(-r, -r));
  p.lineTo(c + QPointF(r, r));
  p.moveTo(c + QPointF(-r, r));
  p.lineTo(c + QPointF(r, -r));
  return p;
}

QImage toQImage(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  return QImage(bgr.data, bgr.cols, bgr.rows, static_cast<qsizetype>(bgr.step), QImage::Format_BGR888).copy();
}

}  // namespace

ViewLegend AppleImageView::legend() const {
  if (!hasImage()) return {};
  ViewLegend l;
  l.title = tr("Colour image of the RGB-D frame, %1 × %2 px").arg(imageSize_.width()).arg(imageSize_.height());
  const auto add = [&](Layer layer, QColor colour, const QString& text, bool outline) {
    if (layerVisible(layer) && itemCount(layer) > 0) l.entries.push_back({colour, text, outline});
  };
  add(DistanceKept, QColor(kDistanceTint.rgb()), tr("P_d: kept by the distance filter"), false);
  add(ColourKept, QColor(kColourTint.rgb()), tr("P_r: kept by the colour filter"), false);
  add(HoughCircles, kHough, tr("Hough circle (split cluster)"), true);
  add(Detections, kGreen, tr("detected apple (sphere)"), true);
  add(GroundTruth, kTruth, tr("ground truth"), true);
  add(Rejected, kRed, tr("rejected by the reviewer"), false);
  l.scales.push_back({transform().m11(), QStringLiteral("px"), false});
  return l;
}

void AppleImageView::drawForeground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawForeground(painter, rect);
  const ViewLegend l = legend();
  if (l.title.isEmpty()) return;
  painter->save();
  painter->resetTransform();
  drawViewLegend(*painter, viewport()->rect(), l);
  painter->restore();
}

AppleImageView::AppleImageView(QWidget* parent) : QGraphicsView(parent), scene_(new QGraphicsScene(this)) {
  setScene(scene_);
  setDragMode(QGraphicsView::ScrollHandDrag);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setRenderHint(QPainter::Antialiasing);
  setBackgroundBrush(QColor(23, 25, 29));
  setMinimumSize(160, 120);
  layers_.fill(true);
  layers_[DistanceKept] = false;  // most of the image: shown on demand
}

void AppleImageView::setSnapshot(AppleSnapshotPtr snapshot) {
  snapshot_ = std::move(snapshot);
  highlighted_ = -1;  // indices of the old detections mean nothing now
  rebuild();
}

void AppleImageView::setGroundTruth(const orchard::FrameTruth& truth) {
  truth_ = truth;
  if (selectedTruth_ >= static_cast<int>(truth_.apples.size())) selectedTruth_ = -1;
  clearLayer(GroundTruth);
  clearLayer(Rejected);
  addTruth();
  restyle();
  applyLayerVisibility();
}

bool AppleImageView::hasImage() const { return image_ != nullptr; }

int AppleImageView::visibleItemCount(Layer layer) const {
  const auto& items = layerItems_[static_cast<std::size_t>(layer)];
  return static_cast<int>(std::count_if(items.begin(), items.end(), [](QGraphicsItem* i) { return i->isVisible(); }));
}

void AppleImageView::clearLayer(Layer layer) {
  for (QGraphicsItem* item : layerItems_[static_cast<std::size_t>(layer)]) delete item;  // children go with it
  layerItems_[static_cast<std::size_t>(layer)].clear();
  if (layer == Detections) detectionItems_.clear(), detectionDiscs_.clear();
  if (layer == GroundTruth) truthItems_.clear(), truthDiscs_.clear();
}

void AppleImageView::rebuild() {
  for (int l = 0; l < LayerCount; ++l) layerItems_[static_cast<std::size_t>(l)].clear();
  detectionItems_.clear(), detectionDiscs_.clear(), truthItems_.clear(), truthDiscs_.clear();
  scene_->clear();
  image_ = nullptr;
  noImage_ = nullptr;
  const QImage img = snapshot_ ? toQImage(snapshot_->color) : QImage();
  if (img.isNull()) {
    // An unorganized cloud has no image: say so instead of an empty view.
    auto* text = scene_->addSimpleText(snapshot_ ? tr("No colour image: the frame is an unorganized cloud (see the 3D view)")
                                                 : tr("No frame"));
    text->setBrush(QColor(200, 204, 210));
    noImage_ = text;
    imageSize_ = {};
    scene_->setSceneRect(text->boundingRect());
    return;
  }
  image_ = scene_->addPixmap(QPixmap::fromImage(img));
  image_->setZValue(-10);
  const bool resized = img.size() != imageSize_;
  imageSize_ = img.size();
  scene_->setSceneRect(QRectF(QPointF(0, 0), QSizeF(imageSize_)));
  addTints();
  addCircles();
  addDetections();
  addTruth();
  restyle();
  applyLayerVisibility();
  if (resized || !userZoomed_) fitImage();
}

void AppleImageView::addTints() {
  const AppleSnapshot& s = *snapshot_;
  // Point i of an organized cloud is pixel (i % width, i / width); other clouds
  // have no pixel grid to tint.
  if (!s.cloud || !s.cloud->isOrganized() || static_cast<int>(s.cloud->width) != imageSize_.width() ||
      static_cast<int>(s.cloud->height) != imageSize_.height())
    return;
  const auto tint = [&](const orchard::apples::IndexList& kept, QColor colour, Layer layer, double z) {
    QImage overlay(imageSize_, QImage::Format_ARGB32_Premultiplied);
    overlay.fill(Qt::transparent);
    auto* px = reinterpret_cast<QRgb*>(overlay.bits());
    const std::size_t n = static_cast<std::size_t>(imageSize_.width()) * static_cast<std::size_t>(imageSize_.height());
    const QRgb value = qPremultiply(colour.rgba());
    for (std::uint32_t i : kept)
      if (i < n) px[i] = value;
    QGraphicsPixmapItem* item = scene_->addPixmap(QPixmap::fromImage(overlay));
    item->setZValue(z);
    layerItems_[layer].push_back(item);
  };
  tint(s.distanceKept, kDistanceTint, DistanceKept, -9);
  tint(s.colorKept, kColourTint, ColourKept, -8);
}

void AppleImageView::addCircles() {
  for (const auto& c : snapshot_->circles) {
    if (!c.inImage || !(c.radius > 0)) continue;  // circles of the orthographic fallback view live elsewhere
    const QPointF centre = sceneAt(c.u, c.v);
    auto* item = scene_->addEllipse(QRectF(centre - QPointF(c.radius, c.radius), QSizeF(2 * c.radius, 2 * c.radius)),
                                    cosmeticPen(kHough, 1.5, Qt::DashLine));
    item->setToolTip(tr("Hough circle of cluster %1, %2 votes").arg(c.cluster).arg(c.votes));
    layerItems_[HoughCircles].push_back(item);
  }
}

std::optional<AppleImageView::Disc> AppleImageView::projected(const Eigen::Vector3d& centre, double diameter) const {
  if (!snapshot_ || !snapshot_->intrinsics || !(centre.z() > 0) || !centre.allFinite() || !(diameter > 0))
    return std::nullopt;
  const auto& k = *snapshot_->intrinsics;
  const Eigen::Vector2d px = k.project(centre);
  const double r = 0.5 * (k.fx + k.fy) * 0.5 * diameter / centre.z();
  if (!px.allFinite() || !std::isfinite(r)) return std::nullopt;
  return Disc{sceneAt(px.x(), px.y()), r, {}};
}

void AppleImageView::addDetections() {
  const auto& apples = snapshot_->apples;
  for (std::size_t i = 0; i < apples.size(); ++i) {
    const auto& a = apples[i];
    std::optional<Disc> d = projected(a.centre, a.diameter);
    // Without intrinsics the core still gives the pixel; draw a fixed circle there.
    if (!d && std::isfinite(a.u) && std::isfinite(a.v)) d = Disc{sceneAt(a.u, a.v), 10, {}};
    if (!d) {
      detectionItems_.push_back(nullptr);
      detectionDiscs_.push_back({});
      continue;
    }
    auto* e = scene_->addEllipse(QRectF(d->centre - QPointF(d->radius, d->radius), QSizeF(2 * d->radius, 2 * d->radius)));
    // Which estimate the diameter is (stage 7), and the other one beside it.
    const QString from = !a.silhouette.valid      ? tr("the sphere's")
                         : a.silhouette.sphereKept ? tr("the sphere's, which fits the outline")
                                                   : tr("from the outline; the sphere's: %1 mm").arg(a.sphereDiameter * 1000, 0, 'f', 1);
    e->setToolTip(tr("Apple %1: diameter %2 mm (%3), z %4 mm, %5 points, %6 inliers")
                      .arg(i)
                      .arg(a.diameter * 1000, 0, 'f', 1)
                      .arg(from)
                      .arg(a.centre.z() * 1000, 0, 'f', 0)
                      .arg(a.indices.size())
                      .arg(a.inliers));
    auto* x = new QGraphicsPathItem(cross(d->centre, 0.6 * d->radius), e);
    x->setPen(cosmeticPen(kRed, 2.5));
    auto* label = new QGraphicsSimpleTextItem(QString::number(i), e);
    label->setBrush(kGreen);
    label->setFlag(QGraphicsItem::ItemIgnoresTransformations);  // readable at any zoom
    label->setPos(d->centre + QPointF(0.75 * d->radius, -0.75 * d->radius));
    e->setZValue(2);
    layerItems_[Detections].push_back(e);
    detectionItems_.push_back(e);
    detectionDiscs_.push_back(*d);
  }
}

void AppleImageView::addTruth() {
  truthItems_.clear(), truthDiscs_.clear();
  if (!snapshot_ || !image_) return;  // drawn once an image (and its geometry) is there
  for (const auto& t : truth_.apples) {
    QAbstractGraphicsShapeItem* item = nullptr;
    Disc d;
    if (t.box) {
      d.box = QRectF(QPointF(t.box->u0, t.box->v0), QPointF(t.box->u1 + 1, t.box->v1 + 1));
      d.centre = d.box.center();
      item = scene_->addRect(d.box);
    } else if (const auto p = projected(t.centre, t.diameter)) {
      d = *p;
      item = scene_->addEllipse(QRectF(d.centre - QPointF(d.radius, d.radius), QSizeF(2 * d.radius, 2 * d.radius)));
    }
    if (item) {
      item->setToolTip(tr("Ground truth %1 %2: diameter %3 mm").arg(QString::fromStdString(t.id), QString::fromStdString(t.kind))
                           .arg(t.diameter * 1000, 0, 'f', 1));
      item->setZValue(1);
      layerItems_[GroundTruth].push_back(item);
    }
    truthItems_.push_back(item);
    truthDiscs_.push_back(d);
  }
  for (const auto& r : truth_.rejected) {
    if (r.object != "apple") continue;
    const auto p = projected(r.position, 0.04);
    if (!p) continue;
    auto* item = scene_->addPath(cross(p->centre, 6), cosmeticPen(kRed, 2));
    item->setToolTip(tr("Rejected detection (false positive)"));
    item->setZValue(3);
    layerItems_[Rejected].push_back(item);
  }
}

void AppleImageView::restyle() {
  rejected_.fill(false, detectionItems_.size());
  const auto& apples = snapshot_ ? snapshot_->apples : std::vector<orchard::apples::Apple>{};
  for (int i = 0; i < detectionItems_.size(); ++i) {
    for (const auto& r : truth_.rejected)
      if (r.object == "apple" && (r.position - apples[static_cast<std::size_t>(i)].centre).norm() < kRejectedMatch)
        rejected_[i] = true;
    auto* e = static_cast<QGraphicsEllipseItem*>(detectionItems_[i]);
    if (!e) continue;
    e->setPen(cosmeticPen(i == highlighted_ ? kYellow : rejected_[i] ? kRed : kGreen, i == highlighted_ ? 3 : 2));
    for (QGraphicsItem* child : e->childItems())
      if (child->type() == QGraphicsPathItem::Type) child->setVisible(rejected_[i]);
  }
  for (int i = 0; i < truthItems_.size(); ++i) {
    auto* item = static_cast<QAbstractGraphicsShapeItem*>(truthItems_[i]);
    if (!item) continue;
    const bool ball = truth_.apples[static_cast<std::size_t>(i)].kind == "ball";
    item->setPen(cosmeticPen(i == selectedTruth_ ? kYellow : ball ? kBall : kTruth, i == selectedTruth_ ? 3 : 1.5));
  }
}

void AppleImageView::applyLayerVisibility() {
  for (int l = 0; l < LayerCount; ++l)
    for (QGraphicsItem* item : layerItems_[static_cast<std::size_t>(l)]) item->setVisible(layers_[static_cast<std::size_t>(l)]);
}

void AppleImageView::setLayerVisible(Layer layer, bool visible) {
  if (layer < 0 || layer >= LayerCount) return;
  layers_[static_cast<std::size_t>(layer)] = visible;
  applyLayerVisibility();
}

void AppleImageView::setSelectedTruth(int index) {
  if (index < -1 || index >= truthItems_.size()) index = -1;
  if (index == selectedTruth_) return;
  selectedTruth_ = index;
  restyle();
  if (index >= 0 && truthItems_[index]) ensureVisible(truthItems_[index], 20, 20);
}

void AppleImageView::highlightDetection(int index) {
  if (index < -1 || index >= detectionItems_.size()) index = -1;
  if (index == highlighted_) return;
  highlighted_ = index;
  restyle();
  if (index >= 0 && detectionItems_[index]) ensureVisible(detectionItems_[index], 20, 20);
}

bool AppleImageView::detectionRejected(int index) const {
  return index >= 0 && index < rejected_.size() && rejected_[index];
}

namespace {

// The smallest of the discs containing the point, -1: none.
template <class Discs>
int smallestAt(const Discs& discs, const QVector<QGraphicsItem*>& items, QPointF scene, double tol) {
  int best = -1;
  double bestArea = 0;
  for (int i = 0; i < discs.size(); ++i) {
    if (!items[i]) continue;
    const auto& d = discs[i];
    double area = 0;
    if (!d.box.isNull()) {
      if (!d.box.adjusted(-tol, -tol, tol, tol).contains(scene)) continue;
      area = d.box.width() * d.box.height();
    } else {
      if (std::hypot(scene.x() - d.centre.x(), scene.y() - d.centre.y()) > d.radius + tol) continue;
      area = M_PI * d.radius * d.radius;
    }
    if (best < 0 || area < bestArea) best = i, bestArea = area;
  }
  return best;
}

}  // namespace

int AppleImageView::truthAt(QPointF pixel, double tol) const {
  if (!layerVisible(GroundTruth)) return -1;  // what is not drawn cannot be picked
  return smallestAt(truthDiscs_, truthItems_, sceneAt(pixel.x(), pixel.y()), tol);
}

int AppleImageView::detectionAt(QPointF pixel, double tol) const {
  if (!layerVisible(Detections)) return -1;
  return smallestAt(detectionDiscs_, detectionItems_, sceneAt(pixel.x(), pixel.y()), tol);
}

void AppleImageView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && image_) {
    const QPointF pixel = pixelAt(mapToScene(event->position().toPoint()));
    const double tol = 4 / std::max(1e-6, zoom());  // 4 screen pixels
    const int t = truthAt(pixel, tol);
    if (t >= 0) {
      setSelectedTruth(t);
      emit truthSelected(t);
      event->accept();  // no panning while pressing on an apple
      return;
    }
    const int d = detectionAt(pixel, tol);
    if (d >= 0) {
      highlightDetection(d);
      emit detectionSelected(d);
      event->accept();
      return;
    }
  }
  QGraphicsView::mousePressEvent(event);
}

void AppleImageView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && image_) {
    const QPointF pixel = pixelAt(mapToScene(event->position().toPoint()));
    if (QRectF(QPointF(-0.5, -0.5), QSizeF(imageSize_)).contains(pixel)) emit addRequested(pixel.x(), pixel.y());
    event->accept();
    return;
  }
  QGraphicsView::mouseDoubleClickEvent(event);
}

void AppleImageView::zoomBy(double factor) {
  setZoom(zoom() * factor);
}

void AppleImageView::setZoom(double scale) {
  if (!std::isfinite(scale) || scale <= 0) return;
  // Bounded so the image neither vanishes nor becomes one pixel.
  const double next = std::clamp(scale, 0.02, 100.0);
  const double current = zoom();
  this->scale(next / current, next / current);
  userZoomed_ = true;
}

void AppleImageView::fitImage() {
  if (imageSize_.isValid()) fitInView(QRectF(QPointF(0, 0), QSizeF(imageSize_)), Qt::KeepAspectRatio);
  userZoomed_ = false;
}

void AppleImageView::resizeEvent(QResizeEvent* event) {
  QGraphicsView::resizeEvent(event);
  if (!userZoomed_) fitImage();
}

void AppleImageView::wheelEvent(QWheelEvent* event) {
  zoomBy(std::pow(1.0015, event->angleDelta().y()));
  event->accept();
}

}  // namespace orchard::gui
