#include "stereo/disparity_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/stereo_image_view.h"

namespace orchard::gui {
namespace {

constexpr double kErrorSpan = 5;  // px: the error map's colours span 0 .. 5

QColor jet(double t) {
  cv::Mat one(1, 1, CV_8U, cv::Scalar(std::clamp(t, 0.0, 1.0) * 255)), c;
  cv::applyColorMap(one, c, cv::COLORMAP_JET);
  const cv::Vec3b b = c.at<cv::Vec3b>(0, 0);
  return {b[2], b[1], b[0]};
}

}  // namespace

DisparityView::DisparityView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(200, 150);
}

void DisparityView::setDisparity(const cv::Mat& d, int range, const cv::Mat& truth, const QString& title) {
  disparity_ = d;
  truth_ = truth;
  range_ = std::max(1, range);
  title_ = title;
  rebuild();
}

void DisparityView::setShowError(bool on) {
  error_ = on;
  rebuild();
}

void DisparityView::rebuild() {
  picture_ = QImage();
  if (disparity_.empty()) {
    update();
    return;
  }
  cv::Mat shown = disparity_.clone(), valid = disparity_ == disparity_;
  double span = range_;
  if (error_ && !truth_.empty()) {
    cv::absdiff(disparity_, truth_, shown);
    valid &= (truth_ == truth_) & (truth_ > 0);
    span = kErrorSpan;
  }
  cv::Mat scaled, colour;
  cv::patchNaNs(shown, 0);
  shown.convertTo(scaled, CV_8U, 255.0 / span);
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar::all(0), ~valid);
  picture_ = toQImage(colour);
  update();
}

QRectF DisparityView::imageRect() const {
  const QRectF area = rect().adjusted(0, 18, -60, 0);  // title above, colour bar at the right
  if (picture_.isNull()) return area;
  const QSizeF s = QSizeF(picture_.size()).scaled(area.size(), Qt::KeepAspectRatio);
  return {QPointF(area.left() + (area.width() - s.width()) / 2, area.top() + (area.height() - s.height()) / 2), s};
}

double DisparityView::valueAt(QPointF q) const {
  const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
  if (disparity_.empty() || x < 0 || y < 0 || x >= disparity_.cols || y >= disparity_.rows)
    return std::numeric_limits<double>::quiet_NaN();
  return disparity_.at<float>(y, x);
}

void DisparityView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 30, 34));
  p.setPen(Qt::white);
  p.drawText(QRectF(0, 0, width(), 18), Qt::AlignCenter, title_ + (error_ ? tr(" - |D - T| (px)") : QString()));
  if (picture_.isNull()) {
    p.drawText(rect(), Qt::AlignCenter, tr("No disparity"));
    return;
  }
  const QRectF r = imageRect();
  p.drawImage(r, picture_);
  // Colour bar: the top is the span's end.
  const double span = error_ && !truth_.empty() ? kErrorSpan : range_;
  const QRectF bar(width() - 50, r.top(), 14, r.height());
  for (int i = 0; i < static_cast<int>(bar.height()); ++i)
    p.fillRect(QRectF(bar.left(), bar.bottom() - i - 1, bar.width(), 1), jet(i / bar.height()));
  p.setPen(Qt::white);
  p.drawText(QPointF(bar.right() + 3, bar.top() + 10), QString::number(span, 'f', 0));
  p.drawText(QPointF(bar.right() + 3, bar.bottom()), "0");
  if (cursor_.x() >= 0) {
    const double v = valueAt(cursor_);
    const QString text = std::isfinite(v) ? tr("(%1, %2): %3 px").arg(int(cursor_.x())).arg(int(cursor_.y())).arg(v, 0, 'f', 2)
                                          : tr("(%1, %2): none").arg(int(cursor_.x())).arg(int(cursor_.y()));
    p.drawText(QRectF(r.left(), r.bottom() - 18, r.width(), 18), Qt::AlignLeft | Qt::AlignVCenter, text);
  }
}

void DisparityView::mouseMoveEvent(QMouseEvent* e) {
  const QRectF r = imageRect();
  if (picture_.isNull() || !r.contains(e->position())) {
    cursor_ = {-1, -1};
  } else {
    cursor_ = {(e->position().x() - r.left()) * picture_.width() / r.width(),
               (e->position().y() - r.top()) * picture_.height() / r.height()};
    emit hovered(cursor_);
  }
  update();
}

}  // namespace orchard::gui
