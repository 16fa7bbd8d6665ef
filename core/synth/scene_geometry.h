#pragma once
// Geometry of the synthetic orchards and a ray tracer over it (internal to
// core/synth). World frame: z up, rows along x, the mean terrain is the plane
// z = tan(slope) * x. Everything is in double: rays reach 25 m and the terrain
// search bisects to 0.1 mm, which float would blur at grazing incidence.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "framework/rng.h"
#include "synth/orchard_scene.h"

namespace orchard::synth {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d dir;  // unit length, so t is a distance in metres
};

// Trunks and branches are capsules (closed ends, smooth forks); leaf clumps and
// rocks ellipsoids; grass patches vertical columns; crates and bins yawed boxes.
// A primitive with density > 0 is a stochastic volume: a ray crossing a path
// length L inside it stops with probability 1 - exp(-density * L).
struct Primitive {
  enum class Shape : std::uint8_t { Capsule, Ellipsoid, Column, Box };
  Shape shape = Shape::Capsule;
  SynthLabel part = SynthLabel::None;
  std::int32_t tree = -1;         // owning tree (index into OrchardScene::trees) or -1
  double density = 0;             // 1/m; 0 = solid
  Eigen::Vector3d p0{0, 0, 0};    // capsule: axis start; other shapes: centre
  Eigen::Vector3d p1{0, 0, 0};    // capsule: axis end
  Eigen::Vector3d size{0, 0, 0};  // capsule (r,-,-); ellipsoid semi-axes; box half extents;
                                  // column (radius, zmin, zmax)
  double yaw = 0;                 // box heading about z (rad)
  std::uint32_t color = 0;        // 0xRRGGBB

  static Primitive capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r);
  static Primitive ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& radii);
  static Primitive column(const Eigen::Vector3d& c, double r, double zmin, double zmax);
  static Primitive box(const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw);

  // Axis-aligned x-y bounds, for the acceleration grid.
  void boundsXY(double& xmin, double& ymin, double& xmax, double& ymax) const;
  // Solid: entry distance in t0 (> 0). Volume: the crossed interval [t0, t1],
  // clipped to t >= 0. False when the ray misses (or starts inside a solid).
  bool intersect(const Ray& ray, double& t0, double& t1) const;
};

// Mean plane plus smooth bumps: a sum of random plane waves (wavelength 1-3 m)
// sampled once into a 0.1 m height field and interpolated bilinearly, so the
// many evaluations of the ground search are cheap.
class Terrain {
 public:
  Terrain() = default;
  // Bumps cover [xmin, xmax] x [ymin, ymax]; outside they hold the edge value.
  Terrain(double slopeDeg, double roughness, double xmin, double ymin, double xmax, double ymax,
          Rng rng);
  double planeHeight(double x) const { return slope_ * x; }
  double height(double x, double y) const { return slope_ * x + bump(x, y); }
  Eigen::Vector3d planeNormal() const;  // unit, pointing up
  // First crossing of the ray with the terrain within (0, tMax].
  bool intersect(const Ray& ray, double tMax, double& t) const;

 private:
  double bump(double x, double y) const;
  double slope_ = 0;  // tan(slope)
  double x0_ = 0, y0_ = 0, cell_ = 0.1;
  int nx_ = 1, ny_ = 1;
  std::vector<float> field_{0.0f};
  double bumpMin_ = 0, bumpMax_ = 0;
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  SynthLabel part = SynthLabel::None;
  int prim = -1;  // index into Scene::prims, -1 for the terrain
};

// Per-render scratch: a "mailbox" stamp per primitive so a primitive spanning
// several grid cells is intersected once per ray (which also keeps its
// stochastic draw single per ray).
struct TraceScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t ray = 0;
};

class Scene {
 public:
  Terrain terrain;
  std::vector<Primitive> prims;
  // > 0: a stochastic volume is made of fixed voxels of this size (m), each
  // solid or empty by a draw from its cell and volumeSeed, so that every ray
  // through a voxel agrees: two cameras see the same leaves (a stereo pair).
  // 0: each ray draws its own free path from raySeed (cheaper; one camera).
  double volumeVoxel = 0;
  std::uint64_t volumeSeed = 0;

  // Buckets the primitives into square cells over [xmin,xmax] x [ymin,ymax];
  // primitives entirely outside are never hit (the caller bounds the ray reach).
  void buildGrid(double cell, double xmin, double ymin, double xmax, double ymax);
  // Nearest hit within (0, tMax]. raySeed drives the stochastic volumes, so a
  // ray gives the same hit whatever order the pixels are traced in.
  Hit trace(const Ray& ray, double tMax, std::uint64_t raySeed, TraceScratch& scratch) const;

 private:
  // A ray's stop in a voxel volume within [t0, t1), if any.
  bool voxelStop(const Ray& ray, std::uint32_t prim, double density, double t0, double t1, double& t) const;
  double gx0_ = 0, gy0_ = 0, gcell_ = 1;
  int gnx_ = 0, gny_ = 0;
  std::vector<std::uint32_t>
      cellStart_;  // CSR: cell c holds cellItems_[cellStart_[c] .. cellStart_[c+1])
  std::vector<std::uint32_t> cellItems_;
};

}  // namespace orchard::synth
