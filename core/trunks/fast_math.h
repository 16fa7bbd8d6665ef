#pragma once
// atan2 is the hot spot of the polar projection (hundreds of thousands of
// points per frame). An odd polynomial on [0, 1] is accurate to 2e-6 rad, far
// below the finest polar resolution (0.1 deg = 1.7e-3 rad); written without
// branches so that the compiler vectorises the loops that call it.
#include <cmath>

namespace orchard::trunks {

inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const float a = mn / (mx + 1e-30f);
  const float s = a * a;
  float r = ((((((-0.01172120f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s -
              0.33262347f) * s + 0.99997726f) * a);
  r = ay > ax ? 1.57079637f - r : r;
  r = x < 0 ? 3.14159274f - r : r;
  return y < 0 ? -r : r;
}

}  // namespace orchard::trunks
