#include "stereo/stereo_image_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/view_legend.h"
#include "stereo/trunk_segmentation.h"

namespace orchard::gui {
namespace {

// Pixels of `mask` tinted with `colour` (alpha 0..255) over `img`.
void tint(QImage& img, const cv::Mat& mask, QColor colour, int alpha) {
  if (mask.empty() || mask.cols != img.width() || mask.rows != img.height()) return;
  const double a = alpha / 255.0;
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    QRgb* row = reinterpret_cast<QRgb*>(img.scanLine(y));
    for (int x = 0; x < mask.cols; ++x)
      if (m[x]) {
        const QRgb p = row[x];
        row[x] = qRgb(static_cast<int>(qRed(p) * (1 - a) + colour.red() * a),
                      static_cast<int>(qGreen(p) * (1 - a) + colour.green() * a),
                      static_cast<int>(qBlue(p) * (1 - a) + colour.blue() * a));
      }
  }
}

void outline(QImage& img, const cv::Mat& mask, QColor colour) {
  if (mask.empty() || mask.cols != img.width() || mask.rows != img.height()) return;
  cv::Mat eroded;
  cv::erode(mask, eroded, cv::Mat());
  const cv::Mat edge = (mask > 0) & ~(eroded > 0);
  for (int y = 0; y < edge.rows; ++y) {
    const uchar* m = edge.ptr<uchar>(y);
    QRgb* row = reinterpret_cast<QRgb*>(img.scanLine(y));
    for (int x = 0; x < edge.cols; ++x)
      if (m[x]) row[x] = colour.rgb();
  }
}

}  // namespace

// One colour per layer, for the drawing and its legend alike.
QColor StereoImageView::layerColour(Layer layer) {
  switch (layer) {
    case Slices: return {255, 255, 255, 70};
    case Valleys: return {255, 255, 255, 150};
    case Boxes: return {255, 60, 60};
    case BrightRemoved: return {255, 235, 0};
    case MadRejected: return {255, 0, 220};
    case Sky: return {0, 230, 255};
    case ContinuityCut: return {255, 140, 0};
    case Mask: return {40, 230, 60};
    case Truth: return {40, 120, 255};
    case LayerCount: break;
  }
  return {};
}

ViewLegend StereoImageView::legend() const {
  if (composed_.isNull()) return {};
  const QString side = side_ == 0 ? tr("Left") : tr("Right");
  ViewLegend l;
  if (raw_ && snapshot_ && snapshot_->input && !(side_ == 0 ? snapshot_->input->leftRaw : snapshot_->input->rightRaw).empty()) {
    l.title = tr("%1 image as read (before rectification)").arg(side);
  } else {
    l.title = segmented_ ? tr("I_s: %1 image segmented (outside the mask black)").arg(side.toLower())
                         : tr("%1 image%2").arg(side, snapshot_ && snapshot_->input && snapshot_->input->rectified
                                                              ? tr(" (rectified)") : QString());
    const QString names[] = {tr("slice borders"),        tr("valleys (every kernel size)"), tr("trunk boxes (after NMS)"),
                             tr("bright points removed"), tr("MAD rejects"),                 tr("sky test discards"),
                             tr("continuity cut"),        tr("trunk mask"),                  tr("ground-truth mask")};
    for (int k = 0; k < LayerCount; ++k) {
      const auto layer = static_cast<Layer>(k);
      if (layer == Truth && truth_.empty()) continue;
      const bool outline = layer == Valleys || layer == Boxes || layer == Truth || layer == Slices;
      if (layerVisible(layer)) l.entries.push_back({layerColour(layer), names[k], outline});
    }
  }
  l.scales.push_back({imageRect().width() / composed_.width(), QStringLiteral("px"), false});
  return l;
}

QImage toQImage(const cv::Mat& mat) {
  if (mat.empty()) return {};
  cv::Mat rgb;
  if (mat.channels() == 1) cv::cvtColor(mat, rgb, cv::COLOR_GRAY2RGB);
  else cv::cvtColor(mat, rgb, cv::COLOR_BGR2RGB);
  return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step), QImage::Format_RGB888)
      .convertToFormat(QImage::Format_RGB32);
}

StereoImageView::StereoImageView(int side, QWidget* parent) : QWidget(parent), side_(side) {
  layers_.fill(false);
  for (Layer l : {Boxes, Mask, Truth, ContinuityCut}) layers_[l] = true;
  setMouseTracking(true);
  setMinimumSize(200, 150);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void StereoImageView::setSnapshot(StereoSnapshotPtr s) {
  snapshot_ = std::move(s);
  compose();
}

void StereoImageView::setTruthMask(const cv::Mat& mask) {
  truth_ = mask.clone();
  compose();
}

void StereoImageView::setLayerVisible(Layer layer, bool visible) {
  layers_[static_cast<std::size_t>(layer)] = visible;
  compose();
}

void StereoImageView::setShowSegmented(bool on) {
  segmented_ = on;
  compose();
}

void StereoImageView::setShowRaw(bool on) {
  raw_ = on;
  compose();
}

void StereoImageView::setEpipolarRow(double row) {
  epipolarRow_ = row;
  update();
}

void StereoImageView::setTool(Tool tool) {
  tool_ = tool;
  stroke_.clear();
  polygon_.clear();
  setCursor(tool == Tool::Inspect ? Qt::ArrowCursor : Qt::CrossCursor);
  update();
}

void StereoImageView::setBrushRadius(int px) {
  px = std::clamp(px, 0, 200);
  if (px == brushRadius_) return;
  brushRadius_ = px;
  emit brushRadiusChanged(px);
  update();
}

void StereoImageView::compose() {
  base_ = QImage();
  composed_ = QImage();
  if (snapshot_ && snapshot_->input) {
    const orchard::stereo::StereoInput& in = *snapshot_->input;
    if (raw_ && !(side_ == 0 ? in.leftRaw : in.rightRaw).empty()) {
      composed_ = base_ = toQImage(side_ == 0 ? in.leftRaw : in.rightRaw);
      update();
      return;
    }
    const cv::Mat& img = side_ == 0 ? in.left : in.right;
    const orchard::stereo::Segmentation& seg = snapshot_->seg[side_];
    base_ = toQImage(segmented_ && !seg.mask.empty() ? orchard::stereo::segmentedImage(img, seg.mask) : img);
    composed_ = base_.copy();
    if (layers_[Sky]) tint(composed_, seg.sky, layerColour(Sky), 110);
    if (layers_[Mask]) tint(composed_, seg.mask, layerColour(Mask), 90);
    if (layers_[BrightRemoved]) tint(composed_, seg.brightRemoved, layerColour(BrightRemoved), 200);
    if (layers_[MadRejected]) tint(composed_, seg.madRejected, layerColour(MadRejected), 200);
    if (layers_[ContinuityCut]) tint(composed_, seg.continuityCut, layerColour(ContinuityCut), 150);
  }
  if (!composed_.isNull() && layers_[Truth]) outline(composed_, truth_, layerColour(Truth));
  update();
}

QRectF StereoImageView::imageRect() const {
  if (composed_.isNull()) return rect();
  const QSizeF s = QSizeF(composed_.size()).scaled(size(), Qt::KeepAspectRatio);
  return {QPointF((width() - s.width()) / 2, (height() - s.height()) / 2), s};
}

QPointF StereoImageView::imageAt(QPointF p) const {
  const QRectF r = imageRect();
  if (composed_.isNull() || r.width() <= 0) return {-1, -1};
  return {(p.x() - r.left()) * composed_.width() / r.width(), (p.y() - r.top()) * composed_.height() / r.height()};
}

QPointF StereoImageView::widgetAt(QPointF q) const {
  const QRectF r = imageRect();
  if (composed_.isNull()) return {};
  return {r.left() + q.x() * r.width() / composed_.width(), r.top() + q.y() * r.height() / composed_.height()};
}

void StereoImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 30, 34));
  if (composed_.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("No stereo pair"));
    return;
  }
  const QRectF r = imageRect();
  p.drawImage(r, composed_);
  const double sx = r.width() / composed_.width(), sy = r.height() / composed_.height();
  const auto box = [&](int x0, int y0, int x1, int y1) {
    return QRectF(r.left() + x0 * sx, r.top() + y0 * sy, (x1 - x0) * sx, (y1 - y0) * sy);
  };
  if (snapshot_ && !raw_) {
    const orchard::stereo::Segmentation& seg = snapshot_->seg[side_];
    if (layers_[Slices]) {
      p.setPen(QPen(layerColour(Slices), 1));
      for (const auto& b : seg.bands) p.drawLine(QPointF(r.left(), r.top() + b.row0 * sy), QPointF(r.right(), r.top() + b.row0 * sy));
    }
    if (layers_[Valleys]) {
      p.setPen(QPen(layerColour(Valleys), 1));
      for (const auto& b : seg.valleys) p.drawRect(box(b.x0, b.row0, b.x1, b.row0 + b.rows));
    }
    if (layers_[Boxes]) {
      p.setPen(QPen(layerColour(Boxes), 2));
      for (const auto& b : seg.boxes) p.drawRect(box(b.x0, b.row0, b.x1, b.row0 + b.rows));
    }
    if (layers_[ContinuityCut]) {
      p.setPen(QPen(layerColour(ContinuityCut), 1, Qt::DashLine));
      const double y = r.top() + seg.borderRow * sy;
      p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
    }
  }
  if (std::isfinite(epipolarRow_)) {
    p.setPen(QPen(QColor(255, 255, 0, 200), 1));
    const double y = r.top() + (epipolarRow_ + 0.5) * sy;
    p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
  }
  // Tools in progress.
  p.setPen(QPen(strokeErase_ ? QColor(255, 80, 80) : QColor(80, 200, 255), std::max(1.0, 2 * brushRadius_ * sx),
                Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  for (int i = 1; i < stroke_.size(); ++i) p.drawLine(widgetAt(stroke_[i - 1]), widgetAt(stroke_[i]));
  if (!polygon_.isEmpty()) {
    p.setPen(QPen(QColor(80, 200, 255), 2));
    QPolygonF poly;
    for (const QPoint& q : polygon_) poly << widgetAt(q);
    if (cursor_.x() >= 0) poly << widgetAt(cursor_);
    p.drawPolyline(poly);
  }
  if ((tool_ == Tool::Brush || tool_ == Tool::Eraser) && cursor_.x() >= 0) {
    p.setPen(QPen(QColor(255, 255, 255, 180), 1));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(widgetAt(cursor_), brushRadius_ * sx, brushRadius_ * sy);
  }
  drawViewLegend(p, rect(), legend());
}

void StereoImageView::mousePressEvent(QMouseEvent* e) {
  const QPointF q = imageAt(e->position());
  const QPoint px(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
  switch (tool_) {
    case Tool::Inspect: emit picked(side_, q); break;
    case Tool::Brush:
    case Tool::Eraser:
      stroke_ = {px};
      strokeErase_ = tool_ == Tool::Eraser || e->button() == Qt::RightButton;
      break;
    case Tool::Polygon:
      if (e->button() == Qt::LeftButton) polygon_ << px;
      break;
    case Tool::Fill: emit fillRequested(side_, px); break;
  }
  update();
}

void StereoImageView::mouseMoveEvent(QMouseEvent* e) {
  cursor_ = imageAt(e->position());
  emit hovered(side_, cursor_);
  if (!stroke_.isEmpty()) {
    const QPoint px(static_cast<int>(std::floor(cursor_.x())), static_cast<int>(std::floor(cursor_.y())));
    if (px != stroke_.back()) stroke_ << px;
  }
  update();
}

void StereoImageView::mouseReleaseEvent(QMouseEvent* e) {
  if (!stroke_.isEmpty()) {
    const QVector<QPoint> path = stroke_;
    stroke_.clear();
    emit strokeFinished(side_, path, brushRadius_, strokeErase_);
  } else if (tool_ == Tool::Polygon && e->button() == Qt::RightButton && polygon_.size() >= 3) {
    const QPolygon poly = polygon_;
    polygon_.clear();
    emit polygonFinished(side_, poly, true);  // right button closes and erases
  }
  update();
}

void StereoImageView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (tool_ != Tool::Polygon) return;
  // The press before a double-click normally added its point already.
  const QPointF q = imageAt(e->position());
  const QPoint px(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
  if (polygon_.isEmpty() || polygon_.back() != px) polygon_ << px;
  if (polygon_.size() < 3) return;
  const QPolygon poly = polygon_;
  polygon_.clear();
  emit polygonFinished(side_, poly, false);
  update();
}

void StereoImageView::wheelEvent(QWheelEvent* e) {
  if (tool_ != Tool::Brush && tool_ != Tool::Eraser) return QWidget::wheelEvent(e);
  setBrushRadius(brushRadius_ + (e->angleDelta().y() > 0 ? 1 : -1));
}

void StereoImageView::leaveEvent(QEvent*) {
  cursor_ = {-1, -1};
  update();
}

}  // namespace orchard::gui
