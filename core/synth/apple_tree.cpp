// buildAppleTree: the layout of a trellis wall of espaliered apple trees in
// front of the camera. Order of construction (each from its own rng stream, so
// changing the leaf density does not move the apples): trellis and wood,
// apples (singles and bunches), leaves.
#include "synth/apple_tree.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "framework/rng.h"
#include "synth/apple_camera.h"

namespace orchard {

namespace {

using Eigen::Vector3d;
using Geometry = AppleSceneGeometry;

enum : std::uint64_t { kWoodStream = 11, kAppleStream = 12, kLeafStream = 13 };

double distanceToSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

Vector3d randomUnit(Rng& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Bark of mature apple wood is grey-brown with R/G of 0.98-1.12, below the
// paper's colour threshold (R/G > 1.22); reddish young shoots would pass it and
// are left out so that the detector's false positives come from its own
// choices, not from an arbitrary bark hue.
Vector3d barkColour(Rng& rng) {
  const double r = rng.uniform(80, 115), g = r / rng.uniform(0.98, 1.12);
  return {r, g, g * rng.uniform(0.78, 0.9)};
}

void addStick(Geometry& geo, const Vector3d& a, const Vector3d& b, double radius, const Vector3d& colour,
              Geometry::StickKind kind, double nir) {
  Geometry::Stick s;
  s.a = a;
  s.b = b;
  s.radius = radius;
  s.colour = colour;
  s.kind = kind;
  s.nir = nir;
  geo.sticks.push_back(s);
}

// Trunks every 0.7-1.0 m in the trellis plane z = D, lateral branches every
// 0.22-0.38 m up each trunk bending towards the aisle, wires every 0.5 m of
// height behind them, maybe one wooden post.
void buildWood(const AppleTreeOptions& o, double xHalf, double yHalf, Geometry& geo, Rng rng) {
  const double D = o.cameraDistance;
  geo.groundY = rng.uniform(1.1, 1.4);
  geo.backZ = D + rng.uniform(3.0, 3.6);
  const double spacing = rng.uniform(0.7, 1.0);
  const double x0 = rng.uniform(-0.5, 0.5) * spacing;
  const int k0 = static_cast<int>(std::floor((-xHalf - x0) / spacing)) - 1;
  for (int k = k0; x0 + k * spacing < xHalf + spacing; ++k) {
    const double xt = x0 + k * spacing;
    const double lean = rng.uniform(-0.05, 0.05);
    const double rt = rng.uniform(0.025, 0.045);
    const Vector3d top(xt - lean, -yHalf - 0.4, D + 0.02), foot(xt + lean, geo.groundY, D + 0.02);
    addStick(geo, top, foot, rt, barkColour(rng), Geometry::StickKind::Branch, 0.35);
    for (double y = -yHalf - 0.2 + rng.uniform(0, 0.3); y < yHalf + 0.2; y += rng.uniform(0.22, 0.38)) {
      const double xAtY = xt + lean * (2 * (y - top.y()) / (foot.y() - top.y()) - 1);
      for (int side = -1; side <= 1; side += 2) {
        if (rng.uniform() > 0.8) continue;
        const double len = rng.uniform(0.3, 0.5), ang = rng.uniform(-0.25, 0.15);
        const double r = rng.uniform(0.007, 0.014);
        const Vector3d a(xAtY, y, D + 0.02);
        const Vector3d b(xAtY + side * len * std::cos(ang), y + len * std::sin(ang), D - rng.uniform(0, 0.12));
        const Vector3d colour = barkColour(rng);
        addStick(geo, a, b, r, colour, Geometry::StickKind::Branch, 0.35);
        // One or two spurs towards the aisle, where fruit hangs on espaliers.
        const int spurs = 1 + static_cast<int>(rng.below(2));
        for (int s = 0; s < spurs; ++s) {
          const Vector3d p = a + rng.uniform(0.3, 0.9) * (b - a);
          const Vector3d q = p + Vector3d(rng.uniform(-0.06, 0.06), rng.uniform(-0.02, 0.08), -rng.uniform(0.04, 0.1));
          addStick(geo, p, q, 0.5 * r, colour, Geometry::StickKind::Branch, 0.35);
        }
      }
    }
  }
  const Vector3d wire(rng.uniform(140, 160), 0, 0);
  for (double h = 0.6; h < 3.2; h += 0.5) {
    const double y = geo.groundY - h;
    if (std::abs(y) > yHalf) continue;
    addStick(geo, {-xHalf, y, D + 0.05}, {xHalf, y, D + 0.05}, 0.00125, {wire.x(), wire.x() + 2, wire.x()},
             Geometry::StickKind::Trellis, 0.15);
  }
  if (o.trellisPost && rng.uniform() < 0.5) {
    const double x = rng.uniform(-0.8, 0.8) * xHalf, r = rng.uniform(0.04, 0.06);
    const double c = rng.uniform(115, 135);  // weathered wood, R/G ~1.09
    addStick(geo, {x, -yHalf - 0.4, D + 0.1}, {x, geo.groundY, D + 0.1}, r, {c, c / 1.09, c / 1.25},
             Geometry::StickKind::Trellis, 0.4);
  }
}

// Colours in 8-bit camera RGB under unit illumination. The paper's filter
// keeps R/G > 1.22 (d1 = 0.09 r - 0.11 g > 0; d2 = 0.12 r - 0.06 g > 0 then
// holds too): red skins sit at R/G 3.5-7, the blush of bicoloured fruit at
// R/G 3-4.5, their yellow-green ground colour and green fruit at R/G <= 1.0.
void colourApple(Geometry::Apple& a, const std::string& kind, Rng& rng) {
  a.pattern = static_cast<std::uint32_t>(rng.next());
  // The blush grows on the sun side: up or out towards the aisle, varied.
  a.blushAxis = Vector3d(rng.uniform(-1, 1), -rng.uniform(0, 1), rng.uniform(-0.8, 0.5)).normalized();
  if (kind == "red") {  // dark red ground, brighter red stripes over half of it
    const double r = rng.uniform(120, 175);
    a.base = {r, r * rng.uniform(0.14, 0.26), r * rng.uniform(0.13, 0.22)};
    const double s = std::min(230.0, r * rng.uniform(1.1, 1.3));
    a.blush = {s, s * rng.uniform(0.28, 0.4), s * rng.uniform(0.15, 0.22)};
    a.blushShare = rng.uniform(0.3, 0.6);
  } else if (kind == "bicoloured") {  // red blush over part of a yellow-green fruit
    const double r = rng.uniform(160, 195);
    a.base = {r, r * rng.uniform(1.0, 1.1), r * rng.uniform(0.3, 0.45)};
    const double s = rng.uniform(150, 185);
    a.blush = {s, s * rng.uniform(0.22, 0.33), s * rng.uniform(0.18, 0.25)};
    a.blushShare = rng.uniform(0.35, 0.65);
  } else {  // green
    const double r = rng.uniform(115, 150);
    a.base = {r, r * rng.uniform(1.25, 1.45), r * rng.uniform(0.35, 0.5)};
    a.blush = a.base;
    a.blushShare = 0;
  }
}

bool appleFits(const Geometry& geo, const Vector3d& c, double r, int touching, double D, double zFront) {
  if (c.z() > D - r - 0.01 || c.z() < zFront - 0.1) return false;
  for (std::size_t j = 0; j < geo.apples.size(); ++j) {
    if (static_cast<int>(j) == touching) continue;
    if ((geo.apples[j].centre - c).norm() < geo.apples[j].radius + r + 1e-6) return false;
  }
  for (const auto& s : geo.sticks)
    if (distanceToSegment(c, s.a, s.b) < r + s.radius + 0.002) return false;
  return true;
}

// Singles and bunches of 2-3 fruit of one kind. A bunch grows by touching a
// random member with a new fruit in a random direction, mostly sideways and
// down (fruit of a spur hang side by side); the centre distance is exactly the
// sum of the radii.
void buildApples(const AppleTreeOptions& o, const CameraIntrinsics& K, Geometry& geo, AppleTruthList& truth,
                 Rng rng) {
  const double D = o.cameraDistance, zFront = D - o.fruitDepth;
  const double f = std::clamp(o.bunchFraction, 0.0, 1.0);
  int bunches = 0;
  const std::pair<const char*, int> kinds[] = {
      {"red", o.redApples}, {"bicoloured", o.bicolouredApples}, {"green", o.greenApples}};
  for (const auto& [kind, count] : kinds) {
    // round(bunchFraction * count) fruit of this kind hang in bunches, placed
    // first (they need the most room); the rest hang singly.
    int inBunches = static_cast<int>(std::lround(f * count));
    for (int left = count; left > 0;) {
      int size = 1;
      if (inBunches >= 2) size = (inBunches == 3 || (inBunches > 4 && rng.uniform() < 0.3)) ? 3 : 2;
      inBunches -= size > 1 ? size : 0;
      const std::size_t first = geo.apples.size();
      bool placed = false;
      for (int attempt = 0; attempt < 300 && !placed; ++attempt) {
        geo.apples.resize(first);
        for (int m = 0; m < size; ++m) {
          Geometry::Apple a;
          a.radius = 0.5 * rng.uniform(o.minDiameter, o.maxDiameter);
          int touching = -1;
          if (m == 0) {
            const double z = rng.uniform(zFront, D - a.radius - 0.01);
            const Eigen::Vector3f p = K.unproject(rng.uniform(0.02, 0.98) * K.width, rng.uniform(0.02, 0.98) * K.height, z);
            a.centre = p.cast<double>();
          } else {
            touching = static_cast<int>(first + rng.below(static_cast<std::uint32_t>(m)));
            Vector3d d = randomUnit(rng);
            d.z() *= 0.4;
            if (d.y() < 0) d.y() *= 0.5;
            d.normalize();
            a.centre = geo.apples[touching].centre + (geo.apples[touching].radius + a.radius) * d;
          }
          if (!appleFits(geo, a.centre, a.radius, touching, D, zFront)) break;
          if (size > 1) a.bunch = bunches;
          // Fruit deep in the canopy get less light.
          a.illumination = rng.uniform(0.75, 1.1) * (1 - 0.3 * (a.centre.z() - zFront) / o.fruitDepth);
          colourApple(a, kind, rng);
          geo.apples.push_back(a);
          placed = m + 1 == size;
        }
      }
      if (!placed) geo.apples.resize(first);  // no room: the scene holds fewer fruit
      if (size > 1 && placed) ++bunches;
      for (std::size_t i = first; i < geo.apples.size(); ++i) {
        AppleTruth t;
        t.id = "apple-" + std::to_string(i);
        t.kind = kind;
        t.centre = geo.apples[i].centre;
        t.diameter = 2 * geo.apples[i].radius;
        truth.push_back(t);
        // The stem, up from the top of the fruit towards its spur.
        const Vector3d top = geo.apples[i].centre - Vector3d(0, 0.85 * geo.apples[i].radius, 0);
        addStick(geo, top, top + Vector3d(rng.uniform(-0.01, 0.01), -0.025, rng.uniform(-0.005, 0.01)),
                 0.0015, {95, 88, 50}, Geometry::StickKind::Branch, 0.35);
      }
      left -= size;
    }
  }
}

Geometry::Leaf makeLeaf(const Vector3d& centre, const Vector3d& normalBias, Rng& rng) {
  Geometry::Leaf l;
  l.centre = centre;
  const double a = rng.uniform(0.03, 0.05);
  l.semi = {a, a * rng.uniform(0.45, 0.6), 0.0015};
  const Vector3d n = (randomUnit(rng) + normalBias).normalized();
  Vector3d t = n.cross(randomUnit(rng));
  if (t.norm() < 1e-6) t = n.unitOrthogonal();
  t.normalize();
  l.axes.row(0) = t.transpose();
  l.axes.row(1) = n.cross(t).transpose();
  l.axes.row(2) = n.transpose();
  const double u = rng.uniform();
  double r;
  if (u < 0.72) {  // upper side, dark green
    r = rng.uniform(35, 75);
    l.colour = {r, r * rng.uniform(1.6, 2.3), r * rng.uniform(0.5, 0.8)};
  } else if (u < 0.92) {  // underside, pale grey-green
    r = rng.uniform(90, 115);
    l.colour = {r, r * rng.uniform(1.2, 1.35), r * rng.uniform(0.7, 0.85)};
  } else {  // yellowing
    r = rng.uniform(110, 140);
    l.colour = {r, r * rng.uniform(1.05, 1.2), r * 0.35};
  }
  l.illumination = rng.uniform(0.6, 1.15);
  return l;
}

// A leaf never cuts into a fruit: its centre and eight points of its rim stay
// outside every apple.
bool leafClear(const Geometry& geo, const Geometry::Leaf& l) {
  for (const auto& a : geo.apples) {
    const double reach = a.radius + l.semi.x();
    if ((l.centre - a.centre).squaredNorm() > reach * reach) continue;
    if ((l.centre - a.centre).norm() < a.radius + l.semi.z()) return false;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * M_PI / 4;
      const Vector3d p = l.centre + l.axes.row(0).transpose() * (l.semi.x() * std::cos(phi)) +
                         l.axes.row(1).transpose() * (l.semi.y() * std::sin(phi));
      if ((p - a.centre).norm() < a.radius + l.semi.z()) return false;
    }
  }
  return true;
}

// The canopy is a slab around the trellis plane (sigma 8 cm, most leaves behind
// the fruit, which hang on the aisle side); occludedFraction of the apples get
// a leaf hanging just in front of them, offset so that it hides part of the fruit.
void buildLeaves(const AppleTreeOptions& o, double xHalf, double yHalf, Geometry& geo, Rng rng) {
  const double D = o.cameraDistance;
  const int n = static_cast<int>(std::lround(std::max(0.0, o.leafDensity) * 4 * xHalf * yHalf));
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      const double z = std::clamp(D - 0.04 + 0.08 * rng.normal(), D - o.fruitDepth - 0.05, D + 0.25);
      const Vector3d c(rng.uniform(-xHalf, xHalf), rng.uniform(-yHalf, yHalf), z);
      Geometry::Leaf l = makeLeaf(c, {0, 0, -0.7}, rng);
      if (!leafClear(geo, l)) continue;
      geo.leaves.push_back(l);
      break;
    }
  }
  for (const auto& a : geo.apples) {
    if (rng.uniform() >= o.occludedFraction) continue;
    for (int attempt = 0; attempt < 10; ++attempt) {
      const double phi = rng.uniform(0, 2 * M_PI), off = a.radius * rng.uniform(0.5, 1.1);
      const Vector3d c = a.centre + Vector3d(off * std::cos(phi), off * std::sin(phi), -a.radius - rng.uniform(0.01, 0.04));
      Geometry::Leaf l = makeLeaf(c, {0, 0, -2.5}, rng);
      if (!leafClear(geo, l)) continue;
      geo.leaves.push_back(l);
      break;
    }
  }
}

}  // namespace

AppleScene buildAppleTree(const AppleTreeOptions& o) {
  AppleScene scene;
  const CameraIntrinsics K = appleCameraIntrinsics(o.camera);
  const double D = o.cameraDistance;
  // The wall is built 0.3 m beyond the view's edges at the trellis plane, so
  // branches and leaves enter the picture from outside it.
  const double xHalf = D * 0.5 * K.width / K.fx + 0.3, yHalf = D * 0.5 * K.height / K.fy + 0.3;
  buildWood(o, xHalf, yHalf, scene.geometry, Rng::stream(o.seed, kWoodStream));
  buildApples(o, K, scene.geometry, scene.truth, Rng::stream(o.seed, kAppleStream));
  buildLeaves(o, xHalf, yHalf, scene.geometry, Rng::stream(o.seed, kLeafStream));
  return scene;
}

}  // namespace orchard
