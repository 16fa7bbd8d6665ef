#pragma once
// atan2 is the hot spot of the polar projection (hundreds of thousands of
// points per frame); an odd polynomial on [0, 1] is accurate to ~1e-5 rad, far
// below the finest polar resolution (0.1 deg = 1.7e-3 rad), and much faster.
#include <cmath>

namespace orchard::trunks {

inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay;
  const float mn = ax > ay ? ay : ax;
  if (mx == 0.0f) return 0.0f;
  const float a = mn / mx;
  const float s = a * a;
  float r = ((((((-0.01172120f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s -
              0.33262347f) * s + 0.99997726f) * a);
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0) r = 3.14159274f - r;
  if (y < 0) r = -r;
  return r;
}

}  // namespace orchard::trunks
