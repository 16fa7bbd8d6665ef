#include "synth/stem_plot.h"

#include <cmath>

#include "framework/rng.h"

namespace orchard {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double stemPlotGround(double x, double y) { return 49 + 0.08 * x + 0.03 * y + 0.05 * std::sin(x) * std::cos(0.7 * y); }

PointCloud renderStemPlot(const StemPlotOptions& o) {
  Rng rng(o.seed);
  const auto noise = [&] { return (rng.uniform() - 0.5) * 0.01; };  // +-5 mm
  PointCloud c;
  for (double x = 0; x <= o.size; x += 0.05)
    for (double y = 0; y <= o.size; y += 0.05) c.points.emplace_back(x, y, stemPlotGround(x, y) + noise());
  for (const PlotStem& s : o.stems) {
    const double z0 = stemPlotGround(s.x, s.y);
    for (double h = 0; h < 6; h += 0.02) {
      const double r = s.diameter / 2 - 0.005 * (h - 1.3);
      for (double a = 0; a < 2 * kPi; a += 0.01 / r)
        c.points.emplace_back(s.x + r * std::cos(a) + noise(), s.y + r * std::sin(a) + noise(), z0 + h);
    }
  }
  if (o.shrubAndFence) {
    // A shrub (a blob of leaves 0.3-1.8 m up) and a straight fence.
    for (int i = 0; i < 4000; ++i) {
      const double a = rng.uniform() * 2 * kPi, r = 0.6 * std::sqrt(rng.uniform());
      c.points.emplace_back(9 + r * std::cos(a), 2 + r * std::sin(a), stemPlotGround(9, 2) + 0.3 + 1.5 * rng.uniform());
    }
    for (double x = 1; x <= 4; x += 0.02)
      for (double h = 0; h < 2; h += 0.02) c.points.emplace_back(x, 11.0, stemPlotGround(x, 11) + h);
  }
  c.setUnorganized();
  c.source = "synthetic stem plot seed " + std::to_string(o.seed);
  return c;
}

}  // namespace orchard
