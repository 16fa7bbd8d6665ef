#pragma once
// A top view's picture: the highest point per cell (what stands out above
// the ground -- trunks, canopy -- is what an annotator or a sensor's pose is
// placed by), coloured from blue at `low` to red at `low + span`; cells with
// no point (NaN) stay the views' dark background.
#include <QColor>
#include <QImage>
#include <algorithm>
#include <cmath>
#include <vector>

namespace orchard::gui {

inline QImage heightImage(const std::vector<float>& top, int w, int h, double low, double span) {
  QImage img(w, h, QImage::Format_RGB32);
  img.fill(QColor(20, 20, 20));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float z = top[static_cast<std::size_t>(r) * w + c];
      if (std::isnan(z)) continue;
      const double t = std::clamp((z - low) / span, 0.0, 1.0);
      img.setPixelColor(c, r, QColor::fromHsvF(0.66 * (1 - t), 0.8, 0.45 + 0.55 * t));
    }
  return img;
}

// Keeps the higher of a cell's value and z (NaN: none yet).
inline void keepHighest(float& cell, float z) { cell = std::isnan(cell) ? z : std::max(cell, z); }

}  // namespace orchard::gui
