#pragma once
// A synthetic terrestrial laser scan of a forest plot, in map coordinates:
// sloping, bumpy ground (around 49 m, as the TreeLS plot), tapering stems
// scanned from every side (or one), a shrub and a fence that are not stems,
// with millimetre noise. The stems are the truth the stem map is checked
// against, and the GUI tests' plot scan.
#include <cstdint>
#include <vector>

#include "framework/cloud.h"

namespace orchard {

struct PlotStem {
  double x = 0, y = 0;
  double diameter = 0.3;  // m at breast height (1.3 m); 1 cm taper per metre
};

struct StemPlotOptions {
  std::vector<PlotStem> stems{{2, 2, 0.30}, {5.5, 3, 0.22}, {3, 7, 0.45}, {8, 8, 0.16}, {10.5, 5, 0.38}};
  double size = 12;          // m: the plot is [0, size]^2
  bool shrubAndFence = true;
  std::uint64_t seed = 1;
};

// The ground's height at (x, y), as rendered.
double stemPlotGround(double x, double y);
PointCloud renderStemPlot(const StemPlotOptions& options);

}  // namespace orchard
