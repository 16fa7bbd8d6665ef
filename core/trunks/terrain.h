#pragma once
// The ground stage 3 keeps (XYZ_P) following the terrain, not only the plane:
// a quadratic surface over the ground frame's x, y, fitted from the plane to
// the points in a band around it that narrows from T_p to T_p/4, and used
// only where it holds 5 % more of them than the plane (terrain.cpp). The paper's orchards are flat;
// a forest plot's ground bends. On the TreeLS pine plot a view's ground ran
// 0.4 m above the RANSAC plane at 1-2 m and 0.75 m below it at 8-9 m, so
// T_p = 0.25 m kept only the 2-6 m ring and the trunks nearer and farther
// cast no shadow on any ground. Heights elsewhere (the trunk zone, the
// density map) stay measured from the plane: following the terrain there
// lost precision on the synthetic orchards and on the pine plot.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orchard::trunks {

struct Terrain {
  // Height above the plane = c . (1, x, y, x^2, xy, y^2), clamped to
  // [lo, hi]: the surface's range over the points it was fitted to, so that
  // it never runs off where no ground was seen.
  std::array<float, 6> c{};
  float lo = 0, hi = 0;
  int fitPoints = 0;  // within T_p/4 of the final surface, of those it was fitted to (0: the plane)
  float at(float x, float y) const {
    const float h = c[0] + c[1] * x + c[2] * y + c[3] * x * x + c[4] * x * y + c[5] * y * y;
    return h < lo ? lo : (h > hi ? hi : h);
  }
};

// Fits the terrain to XYZ_S (input frame; T: into the ground frame): least
// squares on the points within a band of the surface, four times from the
// plane, the band `band` (T_p) twice, then a half and a quarter of it. About
// kTerrainFitPoints points, those with the smallest draws (point_draw.h;
// every k-th without draws): the same whatever order the cloud came in. Flat
// (all zero: the plane) when too few points are in band, or when the surface
// holds fewer than 5 % more of them than the plane within the last band.
inline constexpr std::size_t kTerrainFitPoints = 6000;
Terrain fitTerrain(const std::vector<Eigen::Vector3f>& sample, const std::vector<std::uint32_t>* draws,
                   const Eigen::Isometry3f& T, float band);

}  // namespace orchard::trunks
