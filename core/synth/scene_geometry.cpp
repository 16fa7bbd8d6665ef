#include "synth/scene_geometry.h"

#include <algorithm>
#include <cmath>

namespace orchard::synth {

namespace {

constexpr double kEps = 1e-6;  // m; hits closer than this are the ray's own start
constexpr double kPi = 3.14159265358979323846;

// Entry distance of a ray into a sphere, if the ray starts outside it.
bool sphereEntry(const Ray& ray, const Eigen::Vector3d& c, double r, double& t) {
  const Eigen::Vector3d oc = ray.origin - c;
  const double b = ray.dir.dot(oc);
  const double h = b * b - (oc.squaredNorm() - r * r);
  if (h < 0) return false;
  t = -b - std::sqrt(h);
  return t > kEps;
}

}  // namespace

Primitive Primitive::capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  Primitive p;
  p.shape = Shape::Capsule;
  p.p0 = a;
  p.p1 = b;
  p.size = {r, 0, 0};
  return p;
}

Primitive Primitive::ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& radii) {
  Primitive p;
  p.shape = Shape::Ellipsoid;
  p.p0 = c;
  p.size = radii;
  return p;
}

Primitive Primitive::column(const Eigen::Vector3d& c, double r, double zmin, double zmax) {
  Primitive p;
  p.shape = Shape::Column;
  p.p0 = c;
  p.size = {r, zmin, zmax};
  return p;
}

Primitive Primitive::box(const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw) {
  Primitive p;
  p.shape = Shape::Box;
  p.p0 = c;
  p.size = half;
  p.yaw = yaw;
  return p;
}

void Primitive::boundsXY(double& xmin, double& ymin, double& xmax, double& ymax) const {
  double ex = 0, ey = 0;
  Eigen::Vector3d lo = p0, hi = p0;
  switch (shape) {
    case Shape::Capsule:
      lo = p0.cwiseMin(p1);
      hi = p0.cwiseMax(p1);
      ex = ey = size.x();
      break;
    case Shape::Ellipsoid:
      ex = size.x();
      ey = size.y();
      break;
    case Shape::Column:
      ex = ey = size.x();
      break;
    case Shape::Box: {
      const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
      ex = size.x() * c + size.y() * s;
      ey = size.x() * s + size.y() * c;
      break;
    }
  }
  xmin = lo.x() - ex;
  ymin = lo.y() - ey;
  xmax = hi.x() + ex;
  ymax = hi.y() + ey;
}

bool Primitive::intersect(const Ray& ray, double& t0, double& t1) const {
  const bool volume = density > 0;
  switch (shape) {
    case Shape::Capsule: {
      // The capsule is the union of a finite cylinder and two end spheres; for a
      // ray starting outside, its first hit is the nearest entry into any of
      // them (entering the cylinder through an end disc means entering a sphere
      // first). This also covers rays parallel to the axis.
      const double r = size.x();
      {
        // Bounding-sphere rejection first: most capsules in a cell are missed.
        const Eigen::Vector3d oc = ray.origin - 0.5 * (p0 + p1);
        const double rb = 0.5 * (p1 - p0).norm() + r, b = ray.dir.dot(oc);
        if (b * b - (oc.squaredNorm() - rb * rb) < 0) return false;
      }
      const Eigen::Vector3d ba = p1 - p0, oa = ray.origin - p0;
      const double baba = ba.squaredNorm(), bard = ba.dot(ray.dir), baoa = ba.dot(oa);
      double best = std::numeric_limits<double>::infinity(), t;
      const double a = baba - bard * bard;
      if (a > 1e-12 * baba) {
        const double b = baba * ray.dir.dot(oa) - baoa * bard;
        const double c = baba * oa.squaredNorm() - baoa * baoa - r * r * baba;
        const double h = b * b - a * c;
        if (h >= 0) {
          t = (-b - std::sqrt(h)) / a;
          const double y = baoa + t * bard;
          if (t > kEps && y > 0 && y < baba) best = t;
        }
      }
      if (sphereEntry(ray, p0, r, t)) best = std::min(best, t);
      if (sphereEntry(ray, p1, r, t)) best = std::min(best, t);
      if (!std::isfinite(best)) return false;
      t0 = t1 = best;
      return true;
    }
    case Shape::Ellipsoid: {
      // Scaling space by 1/radii turns it into the unit sphere; t is unchanged.
      const Eigen::Vector3d inv = size.cwiseInverse();
      const Eigen::Vector3d o = (ray.origin - p0).cwiseProduct(inv), d = ray.dir.cwiseProduct(inv);
      const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1;
      const double h = b * b - a * c;
      if (h < 0) return false;
      const double s = std::sqrt(h);
      t0 = (-b - s) / a;
      t1 = (-b + s) / a;
      if (t1 <= kEps) return false;
      if (!volume && t0 <= kEps) return false;
      t0 = std::max(t0, 0.0);
      return true;
    }
    case Shape::Column: {
      const double r = size.x(), zmin = size.y(), zmax = size.z();
      const double ox = ray.origin.x() - p0.x(), oy = ray.origin.y() - p0.y();
      const double dx = ray.dir.x(), dy = ray.dir.y();
      const double a = dx * dx + dy * dy, b = ox * dx + oy * dy, c = ox * ox + oy * oy - r * r;
      double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
      if (a < 1e-14) {
        if (c > 0) return false;  // vertical ray outside the disc
      } else {
        const double h = b * b - a * c;
        if (h < 0) return false;
        const double s = std::sqrt(h);
        lo = (-b - s) / a;
        hi = (-b + s) / a;
      }
      const double dz = ray.dir.z(), oz = ray.origin.z();
      if (std::abs(dz) < 1e-14) {
        if (oz < zmin || oz > zmax) return false;
      } else {
        double za = (zmin - oz) / dz, zb = (zmax - oz) / dz;
        if (za > zb) std::swap(za, zb);
        lo = std::max(lo, za);
        hi = std::min(hi, zb);
      }
      if (hi <= std::max(lo, kEps)) return false;
      if (!volume && lo <= kEps) return false;
      t0 = std::max(lo, 0.0);
      t1 = hi;
      return true;
    }
    case Shape::Box: {
      // Slab test in the box's own axes (yawed about z).
      const double c = std::cos(yaw), s = std::sin(yaw);
      const Eigen::Vector3d o = ray.origin - p0;
      const Eigen::Vector3d lo3(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
      const Eigen::Vector3d ld(c * ray.dir.x() + s * ray.dir.y(), -s * ray.dir.x() + c * ray.dir.y(),
                               ray.dir.z());
      double tn = -std::numeric_limits<double>::infinity(), tf = -tn;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(ld[k]) < 1e-14) {
          if (std::abs(lo3[k]) > size[k]) return false;
          continue;
        }
        double ta = (-size[k] - lo3[k]) / ld[k], tb = (size[k] - lo3[k]) / ld[k];
        if (ta > tb) std::swap(ta, tb);
        tn = std::max(tn, ta);
        tf = std::min(tf, tb);
      }
      if (tf <= std::max(tn, kEps)) return false;
      if (!volume && tn <= kEps) return false;
      t0 = std::max(tn, 0.0);
      t1 = tf;
      return true;
    }
  }
  return false;
}

Terrain::Terrain(double slopeDeg, double roughness, double xmin, double ymin, double xmax, double ymax,
                 Rng rng)
    : slope_(std::tan(slopeDeg * kPi / 180)), x0_(xmin), y0_(ymin) {
  nx_ = std::max(2, static_cast<int>(std::ceil((xmax - xmin) / cell_)) + 1);
  ny_ = std::max(2, static_cast<int>(std::ceil((ymax - ymin) / cell_)) + 1);
  field_.assign(static_cast<std::size_t>(nx_) * ny_, 0.0f);
  if (roughness <= 0) return;
  // Plane waves of random direction and phase give smooth, isotropic bumps.
  constexpr int kWaves = 16;
  double kx[kWaves], ky[kWaves], ph[kWaves];
  for (int i = 0; i < kWaves; ++i) {
    const double wavelength = rng.uniform(1.0, 3.0), dir = rng.uniform(0, 2 * kPi);
    kx[i] = 2 * kPi / wavelength * std::cos(dir);
    ky[i] = 2 * kPi / wavelength * std::sin(dir);
    ph[i] = rng.uniform(0, 2 * kPi);
  }
  double sum = 0, sum2 = 0;
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const double x = x0_ + ix * cell_, y = y0_ + iy * cell_;
      double h = 0;
      for (int i = 0; i < kWaves; ++i) h += std::sin(kx[i] * x + ky[i] * y + ph[i]);
      field_[static_cast<std::size_t>(iy) * nx_ + ix] = static_cast<float>(h);
      sum += h;
      sum2 += h * h;
    }
  }
  // Rescale so the bumps over the rendered area have exactly zero mean (the
  // mean plane is the ground truth's reference) and standard deviation roughness.
  const double n = static_cast<double>(field_.size()), mean = sum / n;
  const double sd = std::sqrt(std::max(sum2 / n - mean * mean, 1e-12));
  bumpMin_ = std::numeric_limits<double>::infinity();
  bumpMax_ = -bumpMin_;
  for (float& f : field_) {
    f = static_cast<float>((f - mean) * roughness / sd);
    bumpMin_ = std::min(bumpMin_, static_cast<double>(f));
    bumpMax_ = std::max(bumpMax_, static_cast<double>(f));
  }
}

Eigen::Vector3d Terrain::planeNormal() const { return Eigen::Vector3d(-slope_, 0, 1).normalized(); }

double Terrain::bump(double x, double y) const {
  const double fx = std::clamp((x - x0_) / cell_, 0.0, nx_ - 1.0);
  const double fy = std::clamp((y - y0_) / cell_, 0.0, ny_ - 1.0);
  const int ix = std::min(static_cast<int>(fx), nx_ - 2), iy = std::min(static_cast<int>(fy), ny_ - 2);
  const double ax = fx - ix, ay = fy - iy;
  const float* r0 = &field_[static_cast<std::size_t>(iy) * nx_ + ix];
  const float* r1 = r0 + nx_;
  return (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
}

bool Terrain::intersect(const Ray& ray, double tMax, double& t) const {
  // Height of the ray above the mean plane is linear in t: g(t) = a + b t. The
  // terrain lies in the band bumpMin..bumpMax above the plane, so only the part
  // of the ray inside that band is searched: short for steep rays, a few metres
  // for the grazing far rays.
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.dir;
  const double a = o.z() - slope_ * o.x(), b = d.z() - slope_ * d.x();
  const double hi = bumpMax_ + 1e-6, lo = bumpMin_ - 1e-6;
  if (a < lo) return false;  // below the ground: nothing sensible to return
  double ts = 0, te = tMax;
  if (a > hi) {
    if (b >= 0) return false;
    ts = (hi - a) / b;
  }
  if (b < 0) te = std::min(te, (lo - a) / b);
  if (ts >= te) return false;
  auto above = [&](double tt) {
    const double x = o.x() + tt * d.x(), y = o.y() + tt * d.y();
    return a + tt * b - bump(x, y);
  };
  // March in steps of one field cell horizontally (bumps have wavelengths of
  // 1 m and more, so a ray cannot cross a crest and back within 0.1 m), then
  // bisect the first sign change.
  const double horiz = std::hypot(d.x(), d.y());
  const double step = std::min(cell_ / std::max(horiz, 1e-9), (te - ts) / 4 + 1e-9);
  double t0 = ts, f0 = above(ts);
  if (f0 <= 0) {
    if (ts <= kEps) return false;
    t = ts;
    return true;
  }
  while (t0 < te) {
    const double t1 = std::min(t0 + step, te);
    const double f1 = above(t1);
    if (f1 <= 0) {
      double l = t0, r = t1;
      for (int i = 0; i < 16; ++i) {
        const double m = 0.5 * (l + r);
        (above(m) > 0 ? l : r) = m;
      }
      t = r;
      return t > kEps;
    }
    t0 = t1;
  }
  return false;
}

void Scene::buildGrid(double cell, double xmin, double ymin, double xmax, double ymax) {
  gcell_ = cell;
  gx0_ = xmin;
  gy0_ = ymin;
  gnx_ = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / cell)));
  gny_ = std::max(1, static_cast<int>(std::ceil((ymax - ymin) / cell)));
  const std::size_t ncell = static_cast<std::size_t>(gnx_) * gny_;
  std::vector<std::uint32_t> count(ncell + 1, 0);
  auto forCells = [&](const Primitive& p, auto&& fn) {
    double x0, y0, x1, y1;
    p.boundsXY(x0, y0, x1, y1);
    const int ix0 = std::max(0, static_cast<int>(std::floor((x0 - gx0_) / cell)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((y0 - gy0_) / cell)));
    const int ix1 = std::min(gnx_ - 1, static_cast<int>(std::floor((x1 - gx0_) / cell)));
    const int iy1 = std::min(gny_ - 1, static_cast<int>(std::floor((y1 - gy0_) / cell)));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) fn(static_cast<std::size_t>(iy) * gnx_ + ix);
  };
  for (const Primitive& p : prims) forCells(p, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
  cellStart_ = count;
  cellItems_.assign(cellStart_.back(), 0);
  std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::uint32_t i = 0; i < prims.size(); ++i)
    forCells(prims[i], [&](std::size_t c) { cellItems_[fill[c]++] = i; });
}

bool Scene::voxelStop(const Ray& ray, std::uint32_t prim, double density, double t0, double t1, double& t) const {
  // Samples every half voxel, so a ray crossing a voxel almost always tests
  // it; a voxel is solid with probability 1 - exp(-density voxel), which keeps
  // the medium's mean free path.
  const double step = 0.5 * volumeVoxel, solid = -std::expm1(-density * volumeVoxel);
  const std::uint64_t salt = volumeSeed ^ (static_cast<std::uint64_t>(prim) * 0x9E3779B97F4A7C15ull);
  for (double s = t0 + 0.5 * step; s < t1; s += step) {
    const Eigen::Vector3d q = ray.origin + s * ray.dir;
    const auto cx = static_cast<std::int64_t>(std::floor(q.x() / volumeVoxel));
    const auto cy = static_cast<std::int64_t>(std::floor(q.y() / volumeVoxel));
    const auto cz = static_cast<std::int64_t>(std::floor(q.z() / volumeVoxel));
    const std::uint64_t cell = static_cast<std::uint64_t>(cx) * 0xC2B2AE3D27D4EB4Full ^
                               static_cast<std::uint64_t>(cy) * 0x165667B19E3779F9ull ^
                               static_cast<std::uint64_t>(cz) * 0x27D4EB2F165667C5ull;
    if (Rng::stream(salt, cell).uniform() < solid) {
      t = s;
      return true;
    }
  }
  return false;
}

Hit Scene::trace(const Ray& ray, double tMax, std::uint64_t raySeed, TraceScratch& scratch) const {
  Hit best;
  double tg;
  if (terrain.intersect(ray, tMax, tg)) {
    best.t = tg;
    best.part = SynthLabel::Ground;
  }
  const double tLimit = std::min(tMax, best.t);
  if (gnx_ == 0 || cellItems_.empty()) return best;
  if (scratch.stamp.size() != prims.size()) scratch.stamp.assign(prims.size(), 0);
  if (++scratch.ray == 0) {
    std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
    scratch.ray = 1;
  }
  // Clip the ray's x-y projection to the grid, then walk its cells in order
  // (Amanatides-Woo DDA), stopping once the best hit lies before the cell exit.
  double tIn = 0, tOut = tLimit;
  const double lo[2] = {gx0_, gy0_}, hi[2] = {gx0_ + gnx_ * gcell_, gy0_ + gny_ * gcell_};
  for (int k = 0; k < 2; ++k) {
    const double o = ray.origin[k], d = ray.dir[k];
    if (std::abs(d) < 1e-12) {
      if (o < lo[k] || o > hi[k]) return best;
      continue;
    }
    double ta = (lo[k] - o) / d, tb = (hi[k] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    tIn = std::max(tIn, ta);
    tOut = std::min(tOut, tb);
  }
  if (tIn > tOut) return best;
  int idx[2], step[2];
  double tNext[2], tDelta[2];
  for (int k = 0; k < 2; ++k) {
    const int n = k == 0 ? gnx_ : gny_;
    const double p = ray.origin[k] + tIn * ray.dir[k], d = ray.dir[k];
    idx[k] = std::clamp(static_cast<int>(std::floor((p - lo[k]) / gcell_)), 0, n - 1);
    step[k] = d >= 0 ? 1 : -1;
    if (std::abs(d) < 1e-12) {
      tNext[k] = tDelta[k] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = lo[k] + (idx[k] + (d >= 0 ? 1 : 0)) * gcell_;
      tNext[k] = (boundary - ray.origin[k]) / d;
      tDelta[k] = gcell_ / std::abs(d);
    }
  }
  for (;;) {
    const double cellExit = std::min(tNext[0], tNext[1]);
    const std::size_t c = static_cast<std::size_t>(idx[1]) * gnx_ + idx[0];
    for (std::uint32_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k) {
      const std::uint32_t pi = cellItems_[k];
      if (scratch.stamp[pi] == scratch.ray) continue;
      scratch.stamp[pi] = scratch.ray;
      const Primitive& p = prims[pi];
      double t0, t1;
      if (!p.intersect(ray, t0, t1) || t0 >= best.t) continue;
      double th = t0;
      if (p.density > 0 && volumeVoxel > 0) {
        if (!voxelStop(ray, pi, p.density, t0, std::min(t1, best.t), th)) continue;
      } else if (p.density > 0) {
        // Free path of an exponential medium; it stops inside only if shorter
        // than the crossed length, i.e. with probability 1 - exp(-density L).
        const double u = Rng::stream(raySeed, pi).uniform();
        const double free = -std::log1p(-u) / p.density;
        if (free >= t1 - t0) continue;
        th = t0 + free;
      }
      if (th < best.t && th <= tMax) {
        best.t = th;
        best.part = p.part;
        best.prim = static_cast<int>(pi);
      }
    }
    if (best.t <= cellExit || cellExit >= tOut) break;
    const int k = tNext[0] < tNext[1] ? 0 : 1;
    idx[k] += step[k];
    tNext[k] += tDelta[k];
    if (idx[k] < 0 || idx[k] >= (k == 0 ? gnx_ : gny_)) break;
  }
  return best;
}

}  // namespace orchard::synth
