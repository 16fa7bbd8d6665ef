#pragma once
// atan2 is the hot spot of the polar projection (hundreds of thousands of
// points per frame). An odd polynomial on [0, 1] is accurate to 2e-6 rad, far
// below the finest polar resolution (0.1 deg = 1.7e-3 rad). It is written as
// pure arithmetic (no branches, no selects) so that GCC vectorises the loops
// that call it without -ffast-math.
#include <cmath>

namespace orchard::trunks {

inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float diff = std::fabs(ax - ay);
  const float mx = 0.5f * (ax + ay + diff), mn = 0.5f * (ax + ay - diff);
  const float a = mn / (mx + 1e-30f);
  const float s = a * a;
  float r = ((((((-0.01172120f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s -
              0.33262347f) * s + 0.99997726f) * a);
  const float swapped = static_cast<float>(ay > ax), negX = static_cast<float>(x < 0);
  r += swapped * (1.57079637f - 2 * r);
  r += negX * (3.14159274f - 2 * r);
  return r * (1.0f - 2.0f * static_cast<float>(y < 0));
}

}  // namespace orchard::trunks
