#include "convex/convex_image_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/view_legend.h"
#include "convex/convex_frame_set.h"

namespace orchard::gui {

namespace cx = orchard::convex;

namespace {

const QColor kGrazing(255, 0, 0), kHoles(0, 80, 255), kRefused(255, 0, 255), kOutline(255, 220, 0);

QColor segmentQColor(int s) {
  const cv::Vec3b c = cx::segmentColour(s);
  return {c[2], c[1], c[0]};
}

QRgb blend(QRgb p, QColor c, double a) {
  return qRgb(static_cast<int>(qRed(p) * (1 - a) + c.red() * a), static_cast<int>(qGreen(p) * (1 - a) + c.green() * a),
              static_cast<int>(qBlue(p) * (1 - a) + c.blue() * a));
}

QColor categoryColour(int category) {
  switch (category) {
    case 1:
      return {40, 230, 60};
    case 2:
      return {255, 150, 0};
    case 3:
      return {230, 0, 230};
    default:
      return {200, 200, 200};
  }
}

}  // namespace

ViewLegend ConvexImageView::legend() const {
  if (composed_.isNull() || !snapshot_ || !snapshot_->input) return {};
  const cx::DepthImage& depth = snapshot_->input->depth;
  const bool colour = color_ && !depth.color.empty();
  ViewLegend l;
  l.title = colour ? tr("Colour image of the frame, %1 × %2 px").arg(base_.width()).arg(base_.height())
                   : tr("Depth image, %1 × %2 px (near bright, far dark, no depth black)").arg(base_.width()).arg(base_.height());
  const int events = static_cast<int>(snapshot_->growing.trace.size());
  if (step_.event >= 0) l.title += tr(" — region growing, event %1 of %2").arg(step_.event + 1).arg(events);
  if (layers_[Mesh]) l.entries.push_back({QColor(255, 255, 255, 120), tr("mesh (kept triangles)"), true});
  if (layers_[Rejected]) {
    l.entries.push_back({kGrazing, tr("triangle rejected: grazing (depth jump)")});
    l.entries.push_back({kHoles, tr("triangle rejected: over a hole")});
  }
  if (layers_[Segments]) {
    l.entries.push_back({segmentQColor(0), tr("segments (one colour each)")});
    if (step_.event >= 0) l.entries.push_back({kRefused, tr("refused so far (hull distance over ε)")});
  }
  if (layers_[Truth] && !snapshot_->input->labels.empty()) l.entries.push_back({kOutline, tr("fruit outline (labels)"), true});
  if (layers_[Marks] && !marks_.empty()) {
    l.entries.push_back({categoryColour(1), tr("C1: one segment"), true});
    l.entries.push_back({categoryColour(2), tr("C2: over-segmented"), true});
    l.entries.push_back({categoryColour(3), tr("C3: merged with other surfaces"), true});
  }
  l.scales.push_back({imageRect().width() / composed_.width(), QStringLiteral("px"), false});
  return l;
}

QImage bgrToQImage(const cv::Mat& mat) {
  if (mat.empty()) return {};
  cv::Mat rgb;
  cv::cvtColor(mat, rgb, mat.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
  return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step), QImage::Format_RGB888)
      .convertToFormat(QImage::Format_RGB32);
}

// The whole depth image, near bright, far dark; what lies beyond the working
// range (no depth in `ranged`) is dimmed rather than hidden, so a range that
// is too short shows the scene it cuts away.
QImage depthToQImage(const cv::Mat& z, const cv::Mat& ranged) {
  if (z.empty()) return {};
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi, nullptr, nullptr, z > 0);
  cv::Mat grey;
  z.convertTo(grey, CV_8U, hi > lo ? -200.0 / (hi - lo) : 0, hi > lo ? 220.0 + 200.0 * lo / (hi - lo) : 0);
  grey.setTo(0, z <= 0);
  if (ranged.size() == z.size()) {
    cv::Mat dim;
    grey.convertTo(dim, CV_8U, 0.3);
    dim.copyTo(grey, (z > 0) & (ranged <= 0));
  }
  return bgrToQImage(grey);
}

ConvexImageView::ConvexImageView(QWidget* parent) : QWidget(parent) {
  layers_.fill(true);
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);  // a click picks the fruit, then 1/2/3 go here
  setMinimumSize(240, 180);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void ConvexImageView::setSnapshot(ConvexSnapshotPtr s) {
  snapshot_ = std::move(s);
  step_ = snapshot_ ? replayGrowth(snapshot_->growing, snapshot_->mesh.triangles(), -1) : GrowTraceStep{};
  compose();
}

void ConvexImageView::setStep(int event) {
  if (!snapshot_) return;
  step_ = replayGrowth(snapshot_->growing, snapshot_->mesh.triangles(), event);
  compose();
}

void ConvexImageView::setMarks(const orchard::FruitMarkList& marks) {
  marks_ = marks;
  update();
}

void ConvexImageView::setSelection(const std::optional<orchard::ImageBox>& box) {
  selection_ = box;
  update();
}

void ConvexImageView::setLayerVisible(Layer layer, bool visible) {
  layers_[static_cast<std::size_t>(layer)] = visible;
  compose();
}

void ConvexImageView::setShowColor(bool on) {
  color_ = on;
  compose();
}

void ConvexImageView::showHoverText(const QString& text) {
  if (text.isEmpty())
    QToolTip::hideText();
  else
    QToolTip::showText(lastGlobal_, text, this);
}

void ConvexImageView::compose() {
  base_ = composed_ = QImage();
  if (!snapshot_ || !snapshot_->input) return update();
  const cx::DepthImage& depth = snapshot_->input->depth;
  base_ = color_ && !depth.color.empty() ? bgrToQImage(depth.color) : depthToQImage(depth.z, snapshot_->ranged.z);
  composed_ = base_.copy();
  const cv::Mat& tri = snapshot_->triangleIndex;
  const cv::Mat& z = snapshot_->ranged.z;
  const cx::TriangleMesh& mesh = snapshot_->mesh;
  if (!tri.empty() && tri.size() == z.size() && composed_.width() == tri.cols && composed_.height() == tri.rows) {
    const bool stepping = step_.event >= 0;
    for (int v = 0; v < tri.rows; ++v) {
      const int* t = tri.ptr<int>(v);
      const float* d = z.ptr<float>(v);
      QRgb* row = reinterpret_cast<QRgb*>(composed_.scanLine(v));
      for (int u = 0; u < tri.cols; ++u) {
        if (t[u] < 0) continue;
        const auto i = static_cast<std::size_t>(t[u]);
        if (!mesh.kept(t[u])) {
          if (layers_[Rejected])
            row[u] = blend(row[u], mesh.rejection[i] == cx::Rejection::Grazing ? kGrazing : kHoles, 0.55);
          continue;
        }
        if (!layers_[Segments] || d[u] <= 0) continue;  // as the label image: owned pixels with depth
        if (step_.segmentOf[i] >= 0)
          row[u] = blend(row[u], segmentQColor(step_.segmentOf[i]), 0.7);
        else if (stepping && step_.refused[i])
          row[u] = blend(row[u], kRefused, 0.7);
      }
    }
  }
  if (layers_[Truth] && !snapshot_->input->labels.empty()) {
    // Each fruit id's own contour: touching fruit keep their shared border.
    const cx::ObjectLabels& labels = snapshot_->input->labels;
    for (const auto& [id, object] : labels.objects) {
      if (!object.fruit) continue;
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(labels.ids == id, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      for (const auto& c : contours)
        for (const cv::Point& p : c)
          if (p.x < composed_.width() && p.y < composed_.height()) composed_.setPixel(p.x, p.y, kOutline.rgb());
    }
  }
  if (layers_[Mesh]) {
    QPainter p(&composed_);
    p.setPen(QPen(QColor(255, 255, 255, 45), 0));
    for (int t = 0; t < mesh.triangles(); ++t) {
      if (!mesh.kept(t)) continue;
      const auto& v = mesh.tri[static_cast<std::size_t>(t)];
      QPointF q[3];
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector2i& px = mesh.pixel[static_cast<std::size_t>(v[static_cast<std::size_t>(e)])];
        q[e] = QPointF(px.x() + 0.5, px.y() + 0.5);
      }
      p.drawPolygon(q, 3);
    }
  }
  update();
}

QRectF ConvexImageView::imageRect() const {
  if (composed_.isNull()) return rect();
  const QSizeF s = QSizeF(composed_.size()).scaled(size(), Qt::KeepAspectRatio);
  return {QPointF((width() - s.width()) / 2, (height() - s.height()) / 2), s};
}

QPointF ConvexImageView::imageAt(QPointF p) const {
  const QRectF r = imageRect();
  if (composed_.isNull() || r.width() <= 0) return {-1, -1};
  return {(p.x() - r.left()) * composed_.width() / r.width(), (p.y() - r.top()) * composed_.height() / r.height()};
}

QPointF ConvexImageView::widgetAt(QPointF q) const {
  const QRectF r = imageRect();
  if (composed_.isNull()) return {};
  return {r.left() + q.x() * r.width() / composed_.width(), r.top() + q.y() * r.height() / composed_.height()};
}

void ConvexImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 30, 34));
  if (composed_.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("No depth image"));
    return;
  }
  p.drawImage(imageRect(), composed_);
  const auto box = [&](const orchard::ImageBox& b) {
    return QRectF(widgetAt({b.u0, b.v0}), widgetAt({b.u1 + 1, b.v1 + 1}));
  };
  if (layers_[Marks])
    for (const orchard::FruitMark& m : marks_) {
      const QColor c = categoryColour(m.category);
      p.setPen(QPen(c, 2));
      p.setBrush(Qt::NoBrush);
      p.drawRect(box(m.box));
      p.drawText(box(m.box).topLeft() + QPointF(3, -3),
                 m.category ? QStringLiteral("C%1").arg(m.category) : QStringLiteral("?"));
    }
  if (selection_) {
    p.setPen(QPen(QColor(0, 230, 255), 1, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawRect(box(*selection_));
  }
  // The event being shown: its triangle outlined, the eye goes to it.
  if (snapshot_ && step_.event >= 0 && snapshot_->growing.trace[static_cast<std::size_t>(step_.event)].triangle >= 0) {
    const cx::GrowEvent& e = snapshot_->growing.trace[static_cast<std::size_t>(step_.event)];
    const auto& v = snapshot_->mesh.tri[static_cast<std::size_t>(e.triangle)];
    QPolygonF poly;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2i& px = snapshot_->mesh.pixel[static_cast<std::size_t>(v[static_cast<std::size_t>(k)])];
      poly << widgetAt({px.x() + 0.5, px.y() + 0.5});
    }
    p.setPen(QPen(e.kind == cx::GrowEvent::Kind::Refused ? kRefused : QColor(255, 255, 0), 2));
    p.drawPolygon(poly);
  }
  drawViewLegend(p, rect(), legend());
}

void ConvexImageView::mousePressEvent(QMouseEvent* e) {
  setFocus(Qt::MouseFocusReason);
  if (e->button() == Qt::LeftButton) emit picked(imageAt(e->position()));
}

void ConvexImageView::mouseMoveEvent(QMouseEvent* e) {
  lastGlobal_ = e->globalPosition().toPoint();
  emit hovered(imageAt(e->position()));
}

void ConvexImageView::keyPressEvent(QKeyEvent* e) {
  if (e->key() >= Qt::Key_1 && e->key() <= Qt::Key_3 && e->modifiers() == Qt::NoModifier) {
    emit categoryKey(e->key() - Qt::Key_0);
    return;
  }
  QWidget::keyPressEvent(e);
}

}  // namespace orchard::gui
