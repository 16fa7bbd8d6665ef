#pragma once
// What a 2D view says about itself, drawn over it in screen pixels whatever
// the zoom: a title (which image this is), a colour legend of the layers
// shown (the paper's Fig. 5 colours in the polar view) and scale bars. So a
// screenshot or a projected demo can be read without the README.
#include <QColor>
#include <QRect>
#include <QString>
#include <vector>

class QPainter;

namespace orchard::gui {

struct LegendEntry {
  QColor colour;
  QString text;
  bool outline = false;  // drawn as an outlined square (candidates, truth) instead of a filled one
};

struct ScaleBar {
  double pixelsPerUnit = 0;  // screen pixels per unit at the current zoom
  QString unit;              // "m", "°"
  bool vertical = false;
};

struct ViewLegend {
  QString title;
  std::vector<LegendEntry> entries;
  std::vector<ScaleBar> scales;
};

// The bar's length in units: the round value (1, 2, 5 x 10^k) whose bar is
// closest to 100 screen pixels.
double niceScaleLength(double pixelsPerUnit);
// Title top left, legend bottom left, scale bars bottom right; painter in
// the viewport's pixel coordinates.
void drawViewLegend(QPainter& painter, const QRect& viewport, const ViewLegend& legend);

}  // namespace orchard::gui
