// The polar view says what it shows: which image (I_k with its steps, or the
// density map), the Fig. 5 colours of the layers that are on, and the scale
// of range (vertical) and bearing (horizontal) at the current zoom.
#include <QPainter>

#include "common/view_legend.h"
#include "trunks/polar_view.h"
#include "trunks/trunk_types.h"

namespace orchard::gui {

namespace {
QColor qcolor(orchard::trunks::Rgb c) { return QColor(c.r, c.g, c.b); }
}  // namespace

ViewLegend PolarView::legend() const {
  const orchard::trunks::PolarGeometry* g = geometry();
  if (!g) return {};
  using orchard::trunks::CoinEvent;
  ViewLegend legend;
  legend.title = density_ ? tr("M_D: density map (at I_%1's %2 m × %3°)").arg(levelCount()).arg(g->mu).arg(g->thetaDeg)
                          : tr("I_%1 of %2: polar image, %3 m × %4° per pixel")
                                .arg(level_ + 1)
                                .arg(levelCount())
                                .arg(g->mu)
                                .arg(g->thetaDeg);
  const QString events[] = {tr("coin start"), tr("drop"), tr("entrance"), tr("exploration"), tr("ejected"),
                            tr("stuck (final)")};
  if (coinCount() > 0)
    for (int e = 0; e <= static_cast<int>(CoinEvent::Stuck); ++e)
      if (layerVisible(static_cast<Layer>(e)))
        legend.entries.push_back({qcolor(orchard::trunks::coinEventColour(static_cast<CoinEvent>(e))), events[e]});
  const bool candidates = detectionCount() > 0;
  if (candidates && layerVisible(CoarseCandidates))
    legend.entries.push_back({qcolor(orchard::trunks::kCoarseCandidateColour), tr("candidate from I_1"), true});
  if (candidates && layerVisible(Candidates)) {
    legend.entries.push_back({qcolor(orchard::trunks::kAcceptedColour), tr("tree (density ≥ T_O)"), true});
    legend.entries.push_back({qcolor(orchard::trunks::kRejectedColour), tr("rejected candidate"), true});
  }
  if (truth_ && layerVisible(GroundTruth)) legend.entries.push_back({kTruthColour, tr("ground truth"), true});
  if (layerVisible(RangeLines)) legend.entries.push_back({kRangeLineColour, tr("5 m and 10 m")});
  // Scene units are image pixels: a row is mu metres, a column theta degrees.
  legend.scales.push_back({transform().m11() / g->thetaDeg, QStringLiteral("°"), false});
  legend.scales.push_back({transform().m22() / g->mu, QStringLiteral("m"), true});
  return legend;
}

void PolarView::drawForeground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawForeground(painter, rect);
  const ViewLegend legend = this->legend();
  if (legend.title.isEmpty()) return;
  painter->save();
  painter->resetTransform();
  drawViewLegend(*painter, viewport()->rect(), legend);
  painter->restore();
}

}  // namespace orchard::gui
