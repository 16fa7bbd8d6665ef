#pragma once
// The polar view's scene items and colours (internal to widgets/trunks): a
// coin's trajectory, a candidate square, and the tooltip of a coin.
#include <QColor>
#include <QGraphicsItem>
#include <QGraphicsRectItem>
#include <QPainterPath>
#include <QString>
#include <array>
#include <vector>

#include "trunks/polar_view.h"

namespace orchard::gui::polar_items {

// Fig. 5 of the paper: the colour code is the core's (trunks/trunk_types.h).
inline QColor qcolor(orchard::trunks::Rgb c) { return QColor(c.r, c.g, c.b); }
inline const QColor kGreen = qcolor(orchard::trunks::kAcceptedColour), kRed = qcolor(orchard::trunks::kRejectedColour),
                    kYellow = qcolor(orchard::trunks::kCoarseCandidateColour), kTruth = PolarView::kTruthColour,
                    kTruthHidden{0, 40, 120}, kRange = PolarView::kRangeLineColour;

// "start (r,c) → drop ×5 → entrance (r,c) → explore ×14 → stuck (r,c), 7.3 m, 12.1°":
// runs of one event are collapsed, so long trajectories stay readable.
QString describeCoin(int index, const orchard::trunks::CoinTrajectory& coin, const orchard::trunks::PolarGeometry& g);

// One coin's trajectory: its pixels in their event colours over a faint line
// through the pixel centres. Event layers are read at paint time, so toggling
// a layer repaints instead of rebuilding thousands of items.
class CoinItem : public QGraphicsItem {
 public:
  CoinItem(const orchard::trunks::CoinTrajectory& coin, const std::array<bool, PolarView::LayerCount>& layers);
  QRectF boundingRect() const override { return box_; }
  QPainterPath shape() const override { return shape_; }  // hover hits the pixels only
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;

 private:
  std::vector<orchard::trunks::CoinStep> steps_;
  const std::array<bool, PolarView::LayerCount>& layers_;  // the view's, outlives the item
  QRectF box_;
  QPainterPath shape_;
};

// A K_O x K_O candidate square; selectable, drawn thicker when selected
// instead of Qt's dashed selection box (which hides the accept colour).
class DetectionItem : public QGraphicsRectItem {
 public:
  DetectionItem(int index, const QRectF& r, const QColor& c);
  int index() const { return index_; }
  void paint(QPainter* p, const QStyleOptionGraphicsItem* o, QWidget* w) override;

 private:
  int index_;
  QColor colour_;
};

}  // namespace orchard::gui::polar_items
