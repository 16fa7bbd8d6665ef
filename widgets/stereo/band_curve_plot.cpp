#include "stereo/band_curve_plot.h"

#include <QPainter>
#include <algorithm>

namespace orchard::gui {

BandCurvePlot::BandCurvePlot(QWidget* parent) : QWidget(parent) { setMinimumSize(300, 140); }

void BandCurvePlot::setSnapshot(StereoSnapshotPtr s) {
  snapshot_ = std::move(s);
  setBand(side_, band_);
}

int BandCurvePlot::bandCount() const {
  return snapshot_ ? static_cast<int>(snapshot_->seg[side_].bands.size()) : 0;
}

void BandCurvePlot::setBand(int side, int band) {
  side_ = std::clamp(side, 0, 1);
  band_ = std::clamp(band, 0, std::max(0, bandCount() - 1));
  update();
}

void BandCurvePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  if (!snapshot_ || bandCount() == 0) {
    p.drawText(rect(), Qt::AlignCenter, tr("No slices yet"));
    return;
  }
  const orchard::stereo::Band& b = snapshot_->seg[side_].bands[static_cast<std::size_t>(band_)];
  const QRectF area = rect().adjusted(40, 20, -10, -20);
  const int w = b.curves.empty() ? 1 : static_cast<int>(b.curves.front().size());
  const auto x = [&](double col) { return area.left() + col * area.width() / std::max(1, w); };
  const auto y = [&](double t) { return area.bottom() - t * area.height(); };
  // The boxes this slice kept.
  for (const auto& box : snapshot_->seg[side_].boxes)
    if (box.band == band_) p.fillRect(QRectF(QPointF(x(box.x0), area.top()), QPointF(x(box.x1), area.bottom())), QColor(255, 200, 200));
  const double alpha = snapshot_->params.has("valley_alpha") ? snapshot_->params.real("valley_alpha") : 0.4;
  p.setPen(QPen(Qt::red, 1, Qt::DashLine));
  p.drawLine(QPointF(area.left(), y(alpha)), QPointF(area.right(), y(alpha)));
  p.drawText(QPointF(area.left() - 36, y(alpha) + 4), QString("a=%1").arg(alpha));
  for (std::size_t k = 0; k < b.curves.size(); ++k) {
    const std::vector<float>& c = b.curves[k];
    const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
    const double range = std::max(1e-6, static_cast<double>(*hi - *lo));
    QPolygonF line;
    for (int i = 0; i < w; ++i) line << QPointF(x(i), y((c[static_cast<std::size_t>(i)] - *lo) / range));
    p.setPen(QPen(QColor::fromHsv(static_cast<int>(k * 50) % 360, 220, 200), 1.2));
    p.drawPolyline(line);
    p.drawText(QPointF(area.right() - 60, area.top() + 12 * (k + 1)), tr("s = %1").arg(b.sizes[k]));
  }
  p.setPen(Qt::black);
  p.drawRect(area);
  p.drawText(QRectF(0, 0, width(), 18), Qt::AlignCenter,
             tr("%1 image, slice %2 (rows %3-%4): normalised curves per kernel size, boxes kept (red)")
                 .arg(side_ == 0 ? tr("Left") : tr("Right"))
                 .arg(band_)
                 .arg(b.row0)
                 .arg(b.row0 + b.rows - 1));
}

}  // namespace orchard::gui
