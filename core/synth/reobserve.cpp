// reobserveCloud: what a virtual camera at a pose would see of a loaded cloud.
// Points carry no surfaces, so each is splatted into a depth buffer as a disc
// about as wide as the gap to its neighbours (oriented along the local surface
// where there is one); the nearest splat per pixel is the visible surface, and
// points well behind it (behind a trunk, say) vanish.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "framework/rng.h"
#include "synth/cloud_surfels.h"
#include "synth/orchard_builder.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_effects.h"

namespace orchard {

using namespace synth;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Where the points are splatted: the camera's own pixels, or for a spinning
// LiDAR an equiangular grid of (nearly) square cells, one azimuth step wide,
// every beamEvery-th row of which is a beam. (A beam sees a thin line, not the 2
// degree tall cell between beams: a trunk above the beam must not hide the
// ground the beam meets.) Depth along a ray is the optical z for a camera and
// the range for a LiDAR.
struct SplatGrid {
  int width = 0, height = 0;
  int beamEvery = 1;  // grid rows per output row
  bool spinning = false, wraps = false;
  Pinhole pin;
  double azTopDeg = 0, azStepDeg = 0, elTopDeg = 0, cellDeg = 0;  // cellDeg: grid rows' step

  explicit SplatGrid(const VirtualCamera& cam) : spinning(cam.spinning) {
    if (!spinning) {
      pin = Pinhole::of(cam);
      width = cam.width;
      height = cam.height;
      return;
    }
    const SensorRays rays = SensorRays::of(cam);
    width = cam.width;
    beamEvery = cam.height > 1 ? std::max(1, static_cast<int>(std::lround(rays.beamStepDeg / rays.azimuthStepDeg))) : 1;
    cellDeg = cam.height > 1 ? rays.beamStepDeg / beamEvery : rays.azimuthStepDeg;
    height = (cam.height - 1) * beamEvery + 1;
    azTopDeg = rays.azimuthTopDeg;
    azStepDeg = rays.azimuthStepDeg;
    elTopDeg = rays.beamTopDeg + 0.5 * cellDeg;  // cell row j spans top - (j, j + 1) cells
    wraps = cam.hfovDeg >= 360 - 1e-9;
  }

  // The grid position (cell centres at +0.5) of a body-frame point, its depth,
  // and grid cells per metre across the line of sight at depth 1. False: behind a
  // camera or too near.
  bool project(const Eigen::Vector3d& b, double& x, double& y, double& depth, double& cellsPerRadian) const {
    if (!spinning) {
      if (b.x() < 0.05) return false;
      depth = b.x();
      x = pin.cx - pin.fx * b.y() / b.x();
      y = pin.cy - pin.fy * b.z() / b.x();
      cellsPerRadian = pin.fx;
      return true;
    }
    depth = b.norm();
    if (depth < 0.05) return false;
    const double az = std::atan2(b.y(), b.x()) * 180 / kPi, el = std::asin(b.z() / depth) * 180 / kPi;
    x = (azTopDeg - az) / azStepDeg;
    if (wraps) x = x - width * std::floor(x / width);
    y = (elTopDeg - el) / cellDeg;
    // An azimuth cell is narrower across the line of sight by cos(el); within
    // a LiDAR's +-15 degrees that is under 4 %, so cells are taken as square.
    cellsPerRadian = 180 / (kPi * azStepDeg);
    return true;
  }

  // The ray through grid position (x, y), scaled so that its depth is 1.
  Eigen::Vector3d ray(double x, double y) const {
    if (!spinning) return pin.rayAt(x, y);
    return azimuthElevationRay(azTopDeg - x * azStepDeg, elTopDeg - y * cellDeg);
  }

  // Grid column x as a stored column (wrapped on a full turn), or -1 off the grid.
  int column(int x) const {
    if (wraps) return ((x % width) + width) % width;
    return x >= 0 && x < width ? x : -1;
  }
};

}  // namespace

Eigen::Isometry3d sensorToWorld(const SensorPose& pose, bool opticalFrame) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Heading about z, then pitch down = rotation about the body's +y.
  Eigen::Matrix3d r = (Eigen::AngleAxisd(pose.yawDeg * kPi / 180, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(pose.pitchDeg * kPi / 180, Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
  if (opticalFrame) r = r * opticalToBodyRotation();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(pose.x, pose.y, pose.z);
  return t;
}

PointCloud reobserveCloud(const PointCloud& world, const SensorPose& pose, const VirtualCamera& cam,
                          std::uint64_t seed) {
  validateCamera(cam);
  const SplatGrid grid(cam);
  const int W = grid.width, H = grid.height;
  const Eigen::Isometry3d worldToBody = sensorToWorld(pose, false).inverse();
  const double reach = 1.15 * cam.maxRange + 0.5;
  constexpr double kMaxSplat = 40;  // cells; caps the cost of very near points

  // Points in the view whose splat can touch the grid, with their grid
  // position, depth and scale.
  struct Seen {
    double x, y, depth, cellsPerRadian;  // cells per metre at depth 1
  };
  std::vector<Eigen::Vector3d> body;
  std::vector<Seen> at;
  std::vector<std::uint32_t> source;
  for (std::size_t i = 0; i < world.points.size(); ++i) {
    const Eigen::Vector3f& p = world.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d b = worldToBody * p.cast<double>();
    Seen s;
    if (b.norm() > reach || !grid.project(b, s.x, s.y, s.depth, s.cellsPerRadian)) continue;
    const bool xOut = !grid.wraps && (s.x < -kMaxSplat || s.x > W + kMaxSplat);
    if (xOut || s.y < -kMaxSplat || s.y > H + kMaxSplat) continue;
    body.push_back(b);
    at.push_back(s);
    source.push_back(static_cast<std::uint32_t>(i));
  }
  // Spacing and normals are properties of the cloud, not the frame: rotations
  // keep them, so the body coordinates serve.
  const Surfels surf = estimateSurfels(body);

  // Splat: discs of radius 0.875 spacing, keeping the nearest depth per cell.
  // On a square lattice no place is farther than 0.71 spacing from a point; the
  // margin covers irregular sampling. (Tuned against ray tracing: re-observing
  // thinned ideal scans of a synthetic orchard, 0.875 let 0.5-0.7 % of points be
  // seen through surfaces and found 84-89 % of the visible ground; 0.75 leaked
  // at wall bases, 1.0 hid far ground.) A disc with a normal
  // takes, at each cell, the depth where the cell's ray meets its plane, so a
  // surface seen at grazing incidence (far ground) stays one surface instead of
  // a staircase of camera-facing discs hiding its own points. The plane depth
  // is kept within 4 spacings of the point: at grazing incidence small normal
  // errors would otherwise throw it metres off.
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> zbuf(static_cast<std::size_t>(W) * H, inf);
  for (std::size_t k = 0; k < body.size(); ++k) {
    const Seen& s = at[k];
    const double sp = surf.spacing[k];
    const Eigen::Vector3d n = surf.normal[k].cast<double>();
    const Eigen::Vector3d& P = body[k];
    // Incidence cosine at the point; below 0.02 (1 degree) the plane is edge-on.
    const double cosInc = std::abs(n.dot(P)) / P.norm();
    const bool oriented = cosInc >= 0.02;
    const double maxDev = std::min(4 * sp, 1.5 * sp / std::max(cosInc, 0.02)), np = n.dot(P);
    const double rho = std::clamp(0.875 * sp * s.cellsPerRadian / s.depth, 0.5, kMaxSplat);
    const int x0 = static_cast<int>(std::floor(s.x - rho)), x1 = static_cast<int>(std::floor(s.x + rho));
    const int y0 = std::max(0, static_cast<int>(std::floor(s.y - rho))),
              y1 = std::min(H - 1, static_cast<int>(std::floor(s.y + rho)));
    const int cx = static_cast<int>(std::floor(s.x)), cy = static_cast<int>(std::floor(s.y));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const int col = grid.column(x);
        if (col < 0) continue;
        const double dx = x + 0.5 - s.x, dy = y + 0.5 - s.y;
        if (dx * dx + dy * dy > rho * rho && !(x == cx && y == cy)) continue;
        double d = s.depth;
        if (oriented) {
          // The ray r (depth 1) meets the plane n.(X - P) = 0 at depth n.P / n.r.
          const double nr = n.dot(grid.ray(x + 0.5, y + 0.5));
          if (std::abs(nr) > 1e-9) d = std::clamp(np / nr, s.depth - maxDev, s.depth + maxDev);
        }
        float& zb = zbuf[static_cast<std::size_t>(y) * W + col];
        zb = std::min(zb, static_cast<float>(d));
      }
    }
  }

  // A point is visible if it is within a tolerance of the nearest surface at
  // its own cell: 3 cm (scan noise), one spacing (plane errors of a disc on
  // curved bark), and 2 % of the depth (at grazing incidence, surface relief
  // and normal errors let a surface's nearer discs pass in front of its own
  // points). At 2-10 m that is 0.1-0.3 m: at most a sliver of ground right
  // behind a trunk survives and its shadow stays. Each pixel keeps its nearest
  // visible point, as a camera returns one depth per pixel; a LiDAR's pixel is
  // a beam's row of cells only.
  std::vector<int> chosen(static_cast<std::size_t>(cam.width) * cam.height, -1);
  for (std::size_t k = 0; k < body.size(); ++k) {
    const int col = grid.column(static_cast<int>(std::floor(at[k].x))), y = static_cast<int>(std::floor(at[k].y));
    if (col < 0 || y < 0 || y >= H || y % grid.beamEvery != 0) continue;
    const double z = at[k].depth, tol = 0.03 + surf.spacing[k] + 0.02 * z;
    if (z > zbuf[static_cast<std::size_t>(y) * W + col] + tol) continue;
    const std::size_t pix = static_cast<std::size_t>(y / grid.beamEvery) * cam.width + col;
    if (chosen[pix] < 0 || z < at[static_cast<std::size_t>(chosen[pix])].depth) chosen[pix] = static_cast<int>(k);
  }

  RangeImage img;
  img.resize(cam.width, cam.height);
  for (std::size_t pix = 0; pix < chosen.size(); ++pix) {
    if (chosen[pix] < 0) continue;
    const Eigen::Vector3d& b = body[static_cast<std::size_t>(chosen[pix])];
    const double r = b.norm();
    img.range[pix] = static_cast<float>(r);
    img.dir[pix] = (b / r).cast<float>();
  }
  applyStereoEffects(img, cam, Rng::stream(seed, 12).next());

  PointCloud out = rangeImageToCloud(img, cam.opticalFrame);
  out.source = (world.source.empty() ? std::string("cloud") : world.source) + " reobserved";
  const bool rgb = world.rgb.size() == world.points.size() && world.hasColor();
  const bool inten = world.intensity.size() == world.points.size() && world.hasIntensity();
  if (rgb) out.rgb.assign(chosen.size(), 0);
  if (inten) out.intensity.assign(chosen.size(), 0.0f);
  for (std::size_t pix = 0; pix < chosen.size(); ++pix) {
    if (chosen[pix] < 0 || !std::isfinite(img.range[pix])) continue;
    const std::uint32_t src = source[static_cast<std::size_t>(chosen[pix])];
    if (rgb) out.rgb[pix] = world.rgb[src];
    if (inten) out.intensity[pix] = world.intensity[src];
  }
  return out;
}

}  // namespace orchard
