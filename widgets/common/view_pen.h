#pragma once
// The pen of the 2D views' overlays: so many screen pixels wide at any zoom
// (cosmetic), so a circle of a trunk's diameter stays a thin ring.
#include <QPen>

namespace orchard::gui {

inline QPen cosmeticPen(const QColor& colour, double width, Qt::PenStyle style = Qt::SolidLine) {
  QPen p(colour, width, style);
  p.setCosmetic(true);
  return p;
}

}  // namespace orchard::gui
