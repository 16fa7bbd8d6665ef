#include "synth/orchard_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "framework/errors.h"

namespace orchard::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

void checkRange(const char* key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << "synthetic orchard option '" << key << "' = " << v << " is out of range [" << lo << ", " << hi
      << "]";
    throw ParamError(m.str());
  }
}

std::uint32_t tint(Rng& rng, int r, int g, int b, int spread) {
  auto c = [&](int v) {
    return static_cast<std::uint32_t>(
        std::clamp(v + static_cast<int>(rng.below(2 * spread + 1)) - spread, 0, 255));
  };
  // One statement per draw: the evaluation order of operands and function
  // arguments is unspecified, and the output must not depend on the compiler.
  const std::uint32_t cr = c(r);
  const std::uint32_t cg = c(g);
  return cr << 16 | cg << 8 | c(b);
}

Eigen::Vector3d fromAzTilt(double az, double tilt) {
  return {std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt)};
}

Eigen::Vector3d randomUnit(Rng& rng) {
  for (;;) {
    const Eigen::Vector3d v{rng.uniform(-1, 1), rng.uniform(-1, 1),
                            rng.uniform(-1, 1)};  // braces: in order
    const double n = v.norm();
    if (n > 1e-3 && n <= 1) return v / n;
  }
}

CameraRig makeRig(const OrchardSceneOptions& o, const Terrain& terrain) {
  CameraRig rig;
  const Eigen::Vector3d n = terrain.planeNormal();
  rig.height = o.cameraHeight;
  rig.foot = {0, o.cameraLateral, terrain.planeHeight(0)};
  rig.centre = rig.foot + o.cameraHeight * n;
  const double yaw = o.cameraYawDeg * kDeg;
  const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d xg = (heading - heading.dot(n) * n).normalized();
  rig.groundToWorld.col(0) = xg;
  rig.groundToWorld.col(1) = n.cross(xg);
  rig.groundToWorld.col(2) = n;
  // Pitching down by theta is a rotation about +y by +theta (x tips towards -z).
  rig.bodyToGround =
      Eigen::AngleAxisd(o.cameraPitchDeg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.bodyToWorld = rig.groundToWorld * rig.bodyToGround;
  return rig;
}

class Builder {
 public:
  Builder(const OrchardSceneOptions& o, OrchardWorld& w)
      : o_(o), w_(w), slope_(std::tan(o.slopeDeg * kDeg)) {}

  void build() {
    const double reach = w_.reach;
    const Eigen::Vector2d cam = w_.rig.foot.head<2>();
    placeTrees(cam);
    placeGrass();
    placeObstacles();
    w_.scene.buildGrid(1.0, cam.x() - reach - 1, cam.y() - reach - 1, cam.x() + reach + 1,
                       cam.y() + reach + 1);
  }

 private:
  // x-y box around the camera that the field of view (widened by 10 degrees)
  // covers out to maxRange + 3 m, so the extended orchard fills every view.
  void viewExtent(double& xmin, double& ymin, double& xmax, double& ymax) const {
    const double r = o_.camera.maxRange + 3, half = o_.camera.hfovDeg / 2 + 10;
    xmin = xmax = ymin = ymax = 0;
    for (double b = -half; b <= half + 1e-9; b += 1.0) {
      const double a = (o_.cameraYawDeg + b) * kDeg;
      xmin = std::min(xmin, r * std::cos(a));
      xmax = std::max(xmax, r * std::cos(a));
      ymin = std::min(ymin, r * std::sin(a));
      ymax = std::max(ymax, r * std::sin(a));
    }
  }

  void placeTrees(const Eigen::Vector2d& cam) {
    const OrchardLayout& L = o_.layout;
    if (o_.rows <= 0 || o_.treesPerRow <= 0) return;
    // Rows sit at half-integer multiples of the row width so the camera line
    // (y = 0 before the lateral offset) runs between the two middle rows.
    const int firstBase = -(o_.rows / 2);
    int jmin = firstBase, jmax = firstBase + o_.rows - 1;
    double xlo = -5, xhiExtra = -1e9;
    if (o_.extendRows) {
      double ex0, ey0, ex1, ey1;
      viewExtent(ex0, ey0, ex1, ey1);
      const double margin = L.canopyRadius + 1;
      jmin = std::min(jmin, static_cast<int>(std::floor((cam.y() + ey0 - margin) / L.rowWidth - 0.5)));
      jmax = std::max(jmax, static_cast<int>(std::ceil((cam.y() + ey1 + margin) / L.rowWidth - 0.5)));
      xlo = std::min(xlo, cam.x() + ex0 - margin);
      xhiExtra = cam.x() + ex1 + margin;
    }
    for (int j = jmin; j <= jmax; ++j) {
      const double y = (j + 0.5) * L.rowWidth;
      rowY_.push_back(y);
      Rng rowRng = Rng::stream(o_.seed, kRowStreamBase + static_cast<std::uint64_t>(j + 500));
      const double phase = rowRng.uniform(0, L.treeSpacing);
      // Slot k is at phase + k * spacing: treesPerRow slots ahead of x = 0, the
      // ones behind down to xlo, and (extended) enough ahead to pass the view.
      const int kmin = static_cast<int>(std::ceil((xlo - phase) / L.treeSpacing));
      const int kmax =
          std::max(o_.treesPerRow - 1, static_cast<int>(std::floor((xhiExtra - phase) / L.treeSpacing)));
      for (int k = kmin; k <= kmax; ++k) {
        const std::uint64_t id = kTreeStreamBase + static_cast<std::uint64_t>(j + 500) * 4096 +
                                 static_cast<std::uint64_t>(k + 2048);
        addTree(phase + k * L.treeSpacing, y, Rng::stream(o_.seed, id));
      }
    }
  }

  void add(Primitive p, SynthLabel part, int tree, std::uint32_t color, double density = 0) {
    p.part = part;
    p.tree = tree;
    p.color = color;
    p.density = density;
    w_.scene.prims.push_back(p);
  }

  void addTree(double x, double y, Rng rng) {
    const OrchardLayout& L = o_.layout;
    const int tid = static_cast<int>(w_.trees.size());
    x += rng.uniform(-0.1, 0.1);
    y += rng.uniform(-0.1, 0.1);
    TreeInfo info;
    info.diameter = L.trunkDiameter * rng.uniform(0.85, 1.15);
    const double r = info.diameter / 2;
    const double leanAz = rng.uniform(0, 2 * kPi);
    const Eigen::Vector3d axis = fromAzTilt(leanAz, rng.uniform(0, 3 * kDeg));
    info.base = {x, y, slope_ * x};
    const double h = L.trunkHeight * rng.uniform(0.9, 1.1);
    info.canopyBottom = L.leafy ? L.canopyBottom + rng.uniform(-0.1, 0.1) : L.canopyBottom;
    w_.trees.push_back(info);
    const std::uint32_t bark = tint(rng, 88, 68, 48, 14);

    // Trunk: three capsules that flare slightly at the base and taper to the
    // fork, joints wobbling by up to 8 mm, so the silhouette is not a perfect
    // cylinder. The first segment starts 0.45 m below the plane to stay buried
    // under the bumps.
    auto wobble = [&] {
      return Eigen::Vector3d{rng.uniform(-0.008, 0.008), rng.uniform(-0.008, 0.008), 0.0};
    };
    const Eigen::Vector3d p0 = info.base - 0.45 * axis, p1 = info.base + 0.25 * h * axis + wobble(),
                          p2 = info.base + 0.6 * h * axis + wobble(),
                          fork = info.base + h * axis + wobble();
    add(Primitive::capsule(p0, p1, r * 1.04), SynthLabel::Trunk, tid, bark);
    add(Primitive::capsule(p1, p2, r), SynthLabel::Trunk, tid, bark);
    add(Primitive::capsule(p2, fork, r * 0.95), SynthLabel::Trunk, tid, bark);

    const double scale = L.canopyRadius / 1.6;
    auto branch = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& dir, double len, double rad,
                      int children) {
      const Eigen::Vector3d b = a + len * dir;
      add(Primitive::capsule(a, b, rad), SynthLabel::Branch, tid, bark);
      for (int c = 0; c < children; ++c) {
        const Eigen::Vector3d start = a + rng.uniform(0.35, 0.9) * len * dir;
        Eigen::Vector3d d2 = (dir + 0.9 * randomUnit(rng)).normalized();
        if (d2.z() < 0.15) d2 = Eigen::Vector3d(d2.x(), d2.y(), std::abs(d2.z()) + 0.15).normalized();
        const double len2 = rng.uniform(0.5, 1.1) * scale;
        const double rad2 = std::max(0.012, rad * rng.uniform(0.4, 0.6));
        add(Primitive::capsule(start, start + len2 * d2, rad2), SynthLabel::Branch, tid, bark);
      }
    };
    const int secondaries = L.leafy ? 0 : 2;
    if (L.vShaped) {
      // Two leaders opening across the row (+-y), as on V-trellised trees.
      for (int side = -1; side <= 1; side += 2) {
        const double az = side * kPi / 2 + rng.uniform(-0.25, 0.25);
        const double tilt = rng.uniform(25, 35) * kDeg;
        const double len = rng.uniform(2.2, 2.8) * scale;
        branch(fork, fromAzTilt(az, tilt), len, r * rng.uniform(0.55, 0.7), secondaries + 1);
      }
    } else {
      const int n = L.leafy ? 3 : 3 + static_cast<int>(rng.below(3));
      const double az0 = rng.uniform(0, 2 * kPi);
      for (int i = 0; i < n; ++i) {
        const double az = az0 + 2 * kPi * i / n + rng.uniform(-0.35, 0.35);
        const double tilt = L.leafy ? rng.uniform(20, 45) * kDeg : rng.uniform(25, 55) * kDeg;
        const double len = L.leafy ? rng.uniform(0.8, 1.3) * scale : rng.uniform(1.2, 2.2) * scale;
        const double rad = r * rng.uniform(0.35, 0.5);
        branch(fork, fromAzTilt(az, tilt), len, rad,
               secondaries + (L.leafy ? 0 : static_cast<int>(rng.below(2))));
      }
    }
    if (L.leafy) addCanopy(tid, fork, info.canopyBottom, rng);
  }

  // Leaf clumps (stochastic ellipsoids) scattered in a dome: the upper half of
  // an ellipsoid over a flattened lower half whose underside is the tree's
  // canopy bottom, drooping by up to 0.1 m at the rim like loaded branches, so
  // that from a camera at about canopy height the canopy hides the ground behind
  // it. Gaps between clumps and thin clump edges let some rays through; clump
  // cores stop nearly all.
  void addCanopy(int tid, const Eigen::Vector3d& fork, double bottom, Rng& rng) {
    const double R = o_.layout.canopyRadius * rng.uniform(0.9, 1.1), Rz = 0.75 * R, Rlow = 0.3 * Rz;
    // Orchards run by machines keep a clear skirt under the canopy: the rim
    // droops a little, never down into the trunk zone the detector uses.
    const double s = R / 1.6, droop = 0.1;
    const Eigen::Vector3d centre(fork.x(), fork.y(), slope_ * fork.x() + bottom + Rlow);
    const int n = std::clamp(static_cast<int>(std::lround(24 * s * s * s)), 8, 80);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d u;
      do {
        u = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      } while (u.squaredNorm() > 1);
      const double rc = rng.uniform(0.35, 0.65) * s;
      const Eigen::Vector3d radii{rc * rng.uniform(0.8, 1.2), rc * rng.uniform(0.8, 1.2),
                                  rc * rng.uniform(0.6, 0.9)};
      const double rim2 = u.x() * u.x() + u.y() * u.y();
      const double dz = u.z() > 0 ? u.z() * (Rz - 0.3 * rc) : u.z() * Rlow;
      Eigen::Vector3d c =
          centre + Eigen::Vector3d(u.x() * (R - 0.5 * rc), u.y() * (R - 0.5 * rc), dz - droop * rim2);
      const double floorZ = slope_ * c.x() + bottom - droop * rim2 + radii.z();
      if (c.z() < floorZ) c.z() = floorZ;
      const std::uint32_t leaf = tint(rng, 58, 118, 42, 16);
      add(Primitive::ellipsoid(c, radii), SynthLabel::Foliage, tid, leaf, rng.uniform(4, 7));
    }
  }

  // A position in front of the camera, half of the time moved onto a tree
  // line: clutter in the rows and in the lane. The region is the same for
  // every sensor (0.9 of the ZED's 90 degree view, out to dmaxFraction of its
  // 20 m), so that the clutter is as dense on the ground whatever sees it.
  // Scaled to each sensor's own view, a short-range camera (an Azure Kinect's
  // 5.5 m) had the six grass patches and three obstacles of a 20 m view
  // crammed into 3 m of it: a bin 2 m ahead hid most of its ground in every
  // frame.
  static constexpr double kClutterFovDeg = 90, kClutterRange = 20;
  Eigen::Vector2d placeInView(Rng& rng, double dmin, double dmaxFraction) {
    const double d = rng.uniform(dmin, std::max(dmin, dmaxFraction * kClutterRange));
    const double b = rng.uniform(-0.45, 0.45) * kClutterFovDeg * kDeg;
    const Eigen::Vector3d p =
        w_.rig.foot + w_.rig.groundToWorld * Eigen::Vector3d(d * std::cos(b), d * std::sin(b), 0);
    Eigen::Vector2d xy = p.head<2>();
    const bool onRow = rng.uniform() < 0.5;
    const double jitter = rng.uniform(-0.4, 0.4);
    if (onRow && !rowY_.empty()) {
      double best = rowY_.front();
      for (double y : rowY_)
        if (std::abs(y - xy.y()) < std::abs(best - xy.y())) best = y;
      xy.y() = best + jitter;
    }
    return xy;
  }

  void placeGrass() {
    Rng rng = Rng::stream(o_.seed, kGrassStream);
    const Terrain& t = w_.scene.terrain;
    for (int i = 0; i < o_.grassPatches; ++i) {
      const double radius = rng.uniform(0.5, 1.5), height = rng.uniform(0.2, 0.5);
      const Eigen::Vector2d xy = placeInView(rng, radius + 1.0, 0.7);
      const double z = t.height(xy.x(), xy.y());
      // The column starts below the local ground (slope over the radius plus
      // bumps) so the grass always grows out of the terrain.
      const double below = 0.35 + std::abs(slope_) * radius;
      const std::uint32_t colour = tint(rng, 108, 142, 58, 18);
      add(Primitive::column({xy.x(), xy.y(), z}, radius, z - below, z + height), SynthLabel::Grass, -1,
          colour, rng.uniform(6, 12));
    }
  }

  void placeObstacles() {
    Rng rng = Rng::stream(o_.seed, kObstacleStream);
    const Terrain& t = w_.scene.terrain;
    std::vector<Eigen::Vector3d> placed;  // x, y, footprint radius
    for (int i = 0; i < o_.obstacles; ++i) {
      const int kind = i == 0 ? 0 : (rng.uniform() < 0.5 ? 1 : 2);  // harvest bin, crate, rock
      Eigen::Vector3d half;
      // A harvest bin (about 1.2 x 1.0 x 0.75 m), as left in orchard rows.
      if (kind == 0) half = Eigen::Vector3d(0.6, 0.5, 0.375) * rng.uniform(0.95, 1.05);
      if (kind == 1)
        half = {0.3 * rng.uniform(0.9, 1.1), 0.2 * rng.uniform(0.9, 1.1), 0.175 * rng.uniform(0.9, 1.1)};
      if (kind == 2) {
        const double r = rng.uniform(0.15, 0.35);
        half = {r * rng.uniform(0.9, 1.15), r * rng.uniform(0.9, 1.15), r * rng.uniform(0.75, 1.0)};
      }
      const double yaw = rng.uniform(0, kPi), foot = std::hypot(half.x(), half.y());
      // Keep clear of trunks (an obstacle fused to a trunk would change its
      // silhouette) and of other obstacles; give up on this one after 30 tries.
      bool ok = false;
      Eigen::Vector2d xy;
      for (int attempt = 0; attempt < 30 && !ok; ++attempt) {
        xy = placeInView(rng, 2.0, 0.6);
        ok = true;
        for (const TreeInfo& tr : w_.trees)
          if ((tr.base.head<2>() - xy).norm() < foot + tr.diameter / 2 + 0.4) ok = false;
        for (const Eigen::Vector3d& q : placed)
          if ((q.head<2>() - xy).norm() < foot + q.z() + 0.3) ok = false;
      }
      if (!ok) continue;
      placed.emplace_back(xy.x(), xy.y(), foot);
      const double z = t.height(xy.x(), xy.y());
      if (kind == 2) {
        // Centre at ground level: a half-buried rock.
        add(Primitive::ellipsoid({xy.x(), xy.y(), z - 0.03}, half), SynthLabel::Obstacle, -1,
            tint(rng, 126, 122, 114, 12));
      } else {
        // Sunk a little so the slope and bumps do not leave it floating.
        const double sink = 0.03 + std::abs(slope_) * foot;
        add(Primitive::box({xy.x(), xy.y(), z - sink + half.z()}, half, yaw), SynthLabel::Obstacle, -1,
            kind == 0 ? tint(rng, 42, 86, 160, 10) : tint(rng, 176, 126, 72, 12));
      }
    }
  }

  const OrchardSceneOptions& o_;
  OrchardWorld& w_;
  double slope_;
  std::vector<double> rowY_;
};

}  // namespace

void validateCamera(const VirtualCamera& c) {
  checkRange("camera.width", c.width, 2, 8192);
  checkRange("camera.height", c.height, 2, 8192);
  // A pinhole's view must stay well short of 180 degrees; a spinning LiDAR's
  // may make a full turn.
  checkRange("camera.hfovDeg", c.hfovDeg, 10, c.spinning ? 360 : 170);
  if (c.spinning) {
    checkRange("camera.beamLowDeg", c.beamLowDeg, -89, 89);
    checkRange("camera.beamHighDeg", c.beamHighDeg, c.beamLowDeg + 0.1, 89);
  }
  checkRange("camera.noiseFloor", c.noiseFloor, 0, 1);
  checkRange("camera.maxRange", c.maxRange, 0.5, 200);
  checkRange("camera.noiseCoeff", c.noiseCoeff, 0, 1);
  checkRange("camera.dropoutNear", c.dropoutNear, 0, 1);
  checkRange("camera.dropoutFar", c.dropoutFar, 0, 1);
  checkRange("camera.dropoutBlobs", c.dropoutBlobs, 0, 1000);
  checkRange("camera.flyingPixels", c.flyingPixels, 0, 1);
  checkRange("camera.correlatedNoise", c.correlatedNoise, 0, 1);
}

void validateSceneOptions(const OrchardSceneOptions& o) {
  validateCamera(o.camera);
  checkRange("rows", o.rows, 0, 200);
  checkRange("treesPerRow", o.treesPerRow, 0, 1000);
  checkRange("slopeDeg", o.slopeDeg, -30, 30);
  checkRange("roughness", o.roughness, 0, 0.5);
  checkRange("grassPatches", o.grassPatches, 0, 1000);
  checkRange("obstacles", o.obstacles, 0, 1000);
  checkRange("cameraHeight", o.cameraHeight, 0.05, 20);
  checkRange("cameraPitchDeg", o.cameraPitchDeg, -80, 80);
  checkRange("cameraYawDeg", o.cameraYawDeg, -360, 360);
  checkRange("cameraLateral", o.cameraLateral, -100, 100);
  checkRange("minVisiblePixels", o.minVisiblePixels, 1, 1e9);
  checkRange("minVisibleReturns", o.minVisibleReturns, 1, 1e9);
  const OrchardLayout& l = o.layout;
  checkRange("layout.rowWidth", l.rowWidth, 0.5, 50);
  checkRange("layout.treeSpacing", l.treeSpacing, 0.3, 50);
  checkRange("layout.trunkDiameter", l.trunkDiameter, 0.01, 3);
  checkRange("layout.trunkHeight", l.trunkHeight, 0.1, 10);
  checkRange("layout.canopyRadius", l.canopyRadius, 0.1, 10);
  checkRange("layout.canopyBottom", l.canopyBottom, 0, 10);
}

OrchardWorld buildOrchardWorld(const OrchardSceneOptions& o) {
  validateSceneOptions(o);
  OrchardWorld w;
  // Rays are traced past maxRange so that noise can bring a true return from
  // just beyond it inside (the cut is made on the measured range).
  w.reach = 1.15 * o.camera.maxRange + 0.5;
  const double side = w.reach + 1;
  w.scene.terrain = Terrain(o.slopeDeg, o.roughness, -side, o.cameraLateral - side, side,
                            o.cameraLateral + side, Rng::stream(o.seed, kTerrainStream));
  w.rig = makeRig(o, w.scene.terrain);
  Builder(o, w).build();
  return w;
}

}  // namespace orchard::synth
