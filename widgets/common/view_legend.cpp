#include "common/view_legend.h"

#include <QFontMetrics>
#include <QPainter>
#include <cmath>

namespace orchard::gui {

namespace {
constexpr int kPad = 6;
const QColor kPanel(0, 0, 0, 160);  // dark, translucent: readable over any image

void panel(QPainter& p, const QRect& r) {
  p.setPen(Qt::NoPen);
  p.setBrush(kPanel);
  p.drawRoundedRect(r, 4, 4);
}
}  // namespace

double niceScaleLength(double pixelsPerUnit) {
  if (!(pixelsPerUnit > 0) || !std::isfinite(pixelsPerUnit)) return 0;
  const double want = 100 / pixelsPerUnit;
  const double decade = std::pow(10.0, std::floor(std::log10(want)));
  double best = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(m * decade - want) < std::abs(best - want)) best = m * decade;
  return best;
}

void drawViewLegend(QPainter& p, const QRect& viewport, const ViewLegend& legend) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, false);
  const QFontMetrics fm(p.font());
  const int line = fm.height();
  if (!legend.title.isEmpty()) {
    const QRect text = fm.boundingRect(legend.title).adjusted(-kPad, -kPad / 2, kPad, kPad / 2);
    const QRect box(viewport.topLeft() + QPoint(kPad, kPad), text.size());
    panel(p, box);
    p.setPen(Qt::white);
    p.drawText(box, Qt::AlignCenter, legend.title);
  }
  if (!legend.entries.empty()) {
    int width = 0;
    for (const auto& e : legend.entries) width = std::max(width, fm.horizontalAdvance(e.text));
    const int swatch = line - 4;
    const QSize size(width + swatch + 3 * kPad, static_cast<int>(legend.entries.size()) * line + kPad);
    const QRect box(QPoint(viewport.left() + kPad, viewport.bottom() - kPad - size.height()), size);
    panel(p, box);
    int y = box.top() + kPad / 2;
    for (const auto& e : legend.entries) {
      const QRect sw(box.left() + kPad, y + 2, swatch, swatch);
      if (e.outline) {
        p.setPen(QPen(e.colour, 2));
        p.setBrush(Qt::NoBrush);
        p.drawRect(sw.adjusted(1, 1, -1, -1));
      } else {
        p.fillRect(sw, e.colour);
      }
      p.setPen(Qt::white);
      p.drawText(QRect(sw.right() + kPad, y, width + kPad, line), Qt::AlignVCenter | Qt::AlignLeft, e.text);
      y += line;
    }
  }
  int right = viewport.right() - kPad;
  for (const ScaleBar& s : legend.scales) {
    const double length = niceScaleLength(s.pixelsPerUnit);
    if (length <= 0) continue;
    const int px = static_cast<int>(std::lround(length * s.pixelsPerUnit));
    const QString label = QString("%1 %2").arg(length).arg(s.unit);
    const int labelWidth = fm.horizontalAdvance(label);
    const QSize size = s.vertical ? QSize(labelWidth + 3 * kPad + 4, std::max(px, line) + 2 * kPad)
                                  : QSize(std::max(px, labelWidth) + 2 * kPad, line + 4 * kPad / 2 + 6);
    const QRect box(QPoint(right - size.width(), viewport.bottom() - kPad - size.height()), size);
    panel(p, box);
    p.setPen(QPen(Qt::white, 2));
    if (s.vertical) {
      const int x = box.left() + kPad + 2, y0 = box.top() + kPad, y1 = y0 + px;
      p.drawLine(x, y0, x, y1);
      p.drawLine(x - 3, y0, x + 3, y0);
      p.drawLine(x - 3, y1, x + 3, y1);
      p.drawText(QRect(x + kPad, box.top(), labelWidth + kPad, box.height()), Qt::AlignVCenter, label);
    } else {
      const int y = box.bottom() - kPad, x0 = box.left() + kPad, x1 = x0 + px;
      p.drawLine(x0, y, x1, y);
      p.drawLine(x0, y - 3, x0, y + 3);
      p.drawLine(x1, y - 3, x1, y + 3);
      p.drawText(QRect(box.left(), box.top() + 2, box.width(), line), Qt::AlignHCenter, label);
    }
    right = box.left() - kPad;
  }
  p.restore();
}

}  // namespace orchard::gui
