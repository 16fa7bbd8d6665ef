#pragma once
// Smooth unit-variance noise over an image, for the virtual sensors (depth
// noise that is correlated across pixels, illumination fields): normals on a
// coarse lattice of `step` pixels, interpolated bilinearly and divided by the
// interpolation's own standard deviation (the norm of the weights), so every
// pixel has variance 1 -- interpolation alone would make mid-cell pixels
// quieter than lattice pixels.
#include <cmath>
#include <vector>

#include "framework/rng.h"

namespace orchard {

class SmoothField {
 public:
  SmoothField(int width, int height, int step, Rng rng)
      : step_(step), gw_(width / step + 2), gh_(height / step + 2) {
    nodes_.resize(static_cast<std::size_t>(gw_) * gh_);
    for (double& n : nodes_) n = rng.normal();
  }
  double at(int u, int v) const {
    const double fx = (u + 0.5) / step_, fy = (v + 0.5) / step_;
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const double ax = fx - ix, ay = fy - iy;
    const double w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    const double* r0 = &nodes_[static_cast<std::size_t>(iy) * gw_ + ix];
    const double* r1 = r0 + gw_;
    const double s = w[0] * r0[0] + w[1] * r0[1] + w[2] * r1[0] + w[3] * r1[1];
    return s / std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
  }

 private:
  int step_, gw_, gh_;
  std::vector<double> nodes_;
};

}  // namespace orchard
