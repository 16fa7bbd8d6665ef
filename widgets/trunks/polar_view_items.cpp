#include "trunks/polar_view_items.h"

#include <QPainter>
#include <QStringList>
#include <QStyleOptionGraphicsItem>

#include "common/view_pen.h"

namespace orchard::gui::polar_items {
namespace {

using orchard::trunks::CoinEvent;
using orchard::trunks::CoinStep;
using orchard::trunks::CoinTrajectory;
using orchard::trunks::PolarGeometry;

PolarView::Layer layerOf(CoinEvent e) { return static_cast<PolarView::Layer>(static_cast<int>(e)); }

QColor colourOf(CoinEvent e) { return qcolor(orchard::trunks::coinEventColour(e)); }

}  // namespace

QString describeCoin(int index, const CoinTrajectory& coin, const PolarGeometry& g) {
  QStringList parts;
  for (std::size_t i = 0; i < coin.steps.size();) {
    std::size_t j = i;
    while (j < coin.steps.size() && coin.steps[j].event == coin.steps[i].event) ++j;
    const CoinStep& s = coin.steps[j - 1];
    const QString name = QString::fromLatin1(orchard::trunks::coinEventName(s.event));
    parts << (j - i > 1 ? QStringLiteral("%1 ×%2").arg(name).arg(j - i)
                        : QStringLiteral("%1 (%2,%3)").arg(name).arg(s.row).arg(s.col));
    i = j;
  }
  QString text = QStringLiteral("Coin %1: %2").arg(index).arg(parts.join(QStringLiteral(" → ")));
  if (!coin.steps.empty()) {
    const CoinStep& last = coin.steps.back();
    text += QStringLiteral("\nends at %1 m, %2°")
                .arg(g.rangeCentre(last.row), 0, 'f', 2)
                .arg(g.bearingCentreDeg(last.col), 0, 'f', 1);
  }
  return text;
}

CoinItem::CoinItem(const CoinTrajectory& coin, const std::array<bool, PolarView::LayerCount>& layers)
    : steps_(coin.steps), layers_(layers) {
  QRectF box;
  for (const CoinStep& s : steps_) {
    const QRectF px(s.col, s.row, 1, 1);
    box = box.united(px);
    shape_.addRect(px);
  }
  box_ = box.adjusted(-0.5, -0.5, 0.5, 0.5);
  setAcceptedMouseButtons(Qt::NoButton);  // clicks go to the candidate square below
  setAcceptHoverEvents(true);
}

void CoinItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
  if (steps_.size() > 1) {
    QPolygonF line;
    for (const CoinStep& s : steps_) line << QPointF(s.col + 0.5, s.row + 0.5);
    p->setPen(cosmeticPen(QColor(255, 255, 255, 70), 1));
    p->drawPolyline(line);
  }
  p->setPen(Qt::NoPen);
  for (const CoinStep& s : steps_)
    if (layers_[static_cast<std::size_t>(layerOf(s.event))]) p->fillRect(QRectF(s.col, s.row, 1, 1), colourOf(s.event));
}

DetectionItem::DetectionItem(int index, const QRectF& r, const QColor& c) : QGraphicsRectItem(r), index_(index), colour_(c) {
  setPen(cosmeticPen(c, 1.5));
  setFlag(ItemIsSelectable);
  setData(0, index);
}

void DetectionItem::paint(QPainter* p, const QStyleOptionGraphicsItem* o, QWidget* w) {
  QStyleOptionGraphicsItem plain(*o);
  plain.state &= ~QStyle::State_Selected;
  setPen(cosmeticPen(isSelected() ? colour_.lighter(150) : colour_, isSelected() ? 4 : 1.5));
  if (isSelected()) p->fillRect(rect(), QColor(colour_.red(), colour_.green(), colour_.blue(), 50));
  QGraphicsRectItem::paint(p, &plain, w);
}

}  // namespace orchard::gui::polar_items
