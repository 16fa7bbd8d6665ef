// Rendering through the sensor model, random orchard-like scenes and their
// files. Every random draw comes from orchard::Rng streams derived from the
// seed, so a seed gives the same images on every platform.
#include "convex/fruit_scenes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "framework/atomic_file.h"
#include "framework/image_file.h"
#include "framework/errors.h"
#include "framework/rng.h"

namespace orchard::convex {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
constexpr double kBaselineM = 0.075;  // projector offset along +x, also the disparity baseline

// Rng streams, one per kind of draw, so switching one sensor effect off leaves
// the others' randomness unchanged.
enum Stream : std::uint64_t { kJitter = 1, kNoise, kHoles, kFruit, kLeaves, kBranches, kBackground };

void stampHoles(cv::Mat& depthM, double fraction, std::uint64_t seed) {
  const int w = depthM.cols, h = depthM.rows;
  const long target = std::lround(std::min(fraction, 1.0) * w * h);
  if (target <= 0) return;
  Rng rng = Rng::stream(seed, kHoles);
  cv::Mat holed = cv::Mat::zeros(h, w, CV_8U);
  const double scale = w / 320.0;  // blob sizes follow the resolution
  long count = 0;
  while (count < target) {
    const double cu = rng.uniform(0, w), cw = rng.uniform(0, h), r = scale * rng.uniform(1.5, 5.0);
    for (int v = std::max(0, int(cw - r)); v <= std::min(h - 1, int(cw + r)); ++v)
      for (int u = std::max(0, int(cu - r)); u <= std::min(w - 1, int(cu + r)); ++u) {
        if ((u - cu) * (u - cu) + (v - cw) * (v - cw) > r * r || holed.at<std::uint8_t>(v, u)) continue;
        holed.at<std::uint8_t>(v, u) = 1;
        depthM.at<float>(v, u) = 0;
        ++count;
      }
  }
}

}  // namespace

const char* objectKindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::Fruit: return "fruit";
    case ObjectKind::Leaf: return "leaf";
    case ObjectKind::Branch: return "branch";
    case ObjectKind::Background: return "background";
  }
  return "unknown";
}

SensorModel SensorModel::none() {
  SensorModel s;
  s.axialNoise = false;
  s.lateralJitterPx = 0;
  s.quantise = false;
  s.maxIncidenceDeg = 0;
  s.projectorShadow = false;
  s.holeFraction = 0;
  s.minRange = 0;
  s.maxRange = std::numeric_limits<double>::infinity();
  return s;
}

DepthCamera DepthCamera::primeSenseQvga() {
  DepthCamera c;
  c.k.fx = c.k.fy = 285;
  c.k.cx = 159.5;
  c.k.cy = 119.5;
  c.k.width = 320;
  c.k.height = 240;
  return c;
}

DepthCamera DepthCamera::kinectVga() {
  DepthCamera c;
  c.k.fx = c.k.fy = 570;
  c.k.cx = 319.5;
  c.k.cy = 239.5;
  c.k.width = 640;
  c.k.height = 480;
  return c;
}

RenderedScene renderScene(const std::vector<ScenePart>& parts, const DepthCamera& camera, const SensorModel& sensor,
                          std::uint64_t seed) {
  const CameraIntrinsics& k = camera.k;
  RenderedScene out;
  out.intrinsics = k;
  out.intrinsics.depthUnitM = 0.001;
  out.labels = cv::Mat::zeros(k.height, k.width, CV_16U);
  out.exactZ = cv::Mat::zeros(k.height, k.width, CV_32F);
  std::set<int> seen;
  for (const ScenePart& p : parts)
    if (seen.insert(p.object.id).second) out.objects.push_back(p.object);

  const RayCaster caster(parts);
  Rng jitter = Rng::stream(seed, kJitter), noise = Rng::stream(seed, kNoise);
  const double inf = std::numeric_limits<double>::infinity();
  const double cosMax = sensor.maxIncidenceDeg > 0 ? std::cos(sensor.maxIncidenceDeg * kDeg) : -1;
  const double fb = k.fx * kBaselineM;
  const Vector3d projector(kBaselineM, 0, 0);
  cv::Mat depthM = cv::Mat::zeros(k.height, k.width, CV_32F);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      // dir.z = 1, so t is the z of the hit.
      const Vector3d centreRay((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
      const std::optional<RayHit> exact = caster.nearest(Vector3d::Zero(), centreRay, 0, inf);
      if (exact) {
        out.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(parts[exact->part].object.id);
        out.exactZ.at<float>(v, u) = static_cast<float>(exact->t);
      }
      Vector3d ray = centreRay;
      std::optional<RayHit> hit = exact;
      if (sensor.lateralJitterPx > 0) {
        const double ju = sensor.lateralJitterPx * jitter.normal(), jv = sensor.lateralJitterPx * jitter.normal();
        ray = Vector3d((u + ju - k.cx) / k.fx, (v + jv - k.cy) / k.fy, 1);
        hit = caster.nearest(Vector3d::Zero(), ray, 0, inf);
      }
      if (!hit) continue;
      if (std::abs(hit->normal.dot(ray)) < cosMax * ray.norm()) continue;
      const Vector3d point = hit->t * ray;
      // The projector ray reaches the point at t = 1; a hit clearly before it is an occluder.
      if (sensor.projectorShadow && caster.blocked(projector, point - projector, 1e-9, 1 - 1e-5)) continue;
      double z = hit->t;
      if (sensor.quantise) z = fb / (std::round(8 * fb / z) / 8);
      if (sensor.axialNoise) z += (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) * noise.normal();
      depthM.at<float>(v, u) = static_cast<float>(z);
    }
  }
  stampHoles(depthM, sensor.holeFraction, seed);
  out.depthMm = cv::Mat::zeros(k.height, k.width, CV_16U);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const double z = depthM.at<float>(v, u);
      if (z <= 0 || z < sensor.minRange || z > sensor.maxRange) continue;
      out.depthMm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min(65535.0, std::round(z * 1000)));
    }
  return out;
}

namespace {

// Uniformly random rotation (Shoemake's quaternion from three uniforms).
Matrix3d randomRotation(Rng& rng) {
  const double a = rng.uniform(), b = rng.uniform(0, 2 * kPi), c = rng.uniform(0, 2 * kPi);
  const double s = std::sqrt(1 - a), t = std::sqrt(a);
  return Eigen::Quaterniond(t * std::cos(c), s * std::sin(b), s * std::cos(b), t * std::sin(c))
      .toRotationMatrix();
}

// A unit vector between minAngle and maxAngle off `axis` (uniform in angle, not in area).
Vector3d tilted(const Vector3d& axis, double minAngle, double maxAngle, Rng& rng) {
  const Vector3d a = axis.normalized();
  const Vector3d side = a.unitOrthogonal();
  const Vector3d perp = Eigen::AngleAxisd(rng.uniform(0, 2 * kPi), a) * side;
  return Eigen::AngleAxisd(rng.uniform(minAngle, maxAngle), a.cross(perp).normalized()) * a;
}

Vector3d randomPerpendicular(const Vector3d& n, Rng& rng) {
  return Eigen::AngleAxisd(rng.uniform(0, 2 * kPi), n.normalized()) * n.unitOrthogonal();
}

double segmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - s * ab).norm();
}

struct Fruit {
  Vector3d centre;
  Matrix3d axes;     // semi-axis columns
  double bound;      // bounding radius
  double pixRadius;  // bound projected at the centre's depth
  Eigen::Vector2d pixel;
  bool hasTightLeaf = false;
};

std::vector<Fruit> placeFruit(const FruitSceneOptions& o, std::vector<ScenePart>& parts, int& nextId) {
  const CameraIntrinsics& k = o.camera.k;
  Rng rng = Rng::stream(o.seed, kFruit);
  const int n = o.minFruit + static_cast<int>(rng.below(static_cast<std::uint32_t>(o.maxFruit - o.minFruit + 1)));
  std::vector<Fruit> fruit;
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 300; ++attempt) {
      const double r = rng.uniform(0.020, 0.040);
      const bool ellipsoid = rng.uniform() < o.ellipsoidFraction;
      const bool dimpled = rng.uniform() < o.dimpleFraction;
      const Vector3d semi = ellipsoid ? Vector3d(r, r * rng.uniform(0.8, 1.2), r * rng.uniform(0.8, 1.2))
                                      : Vector3d(r, r, r);
      Fruit f;
      f.bound = semi.maxCoeff();
      if (!fruit.empty() && rng.uniform() < 0.3) {
        // Touching a placed fruit, mostly side by side as seen from the camera.
        const Fruit& other = fruit[rng.below(static_cast<std::uint32_t>(fruit.size()))];
        const double phi = rng.uniform(0, 2 * kPi);
        const Vector3d dir = Vector3d(std::cos(phi), std::sin(phi), rng.uniform(-0.5, 0.5)).normalized();
        f.centre = other.centre + (f.bound + other.bound) * dir;
      } else {
        const double z = rng.uniform(0.35, 0.55);
        f.centre = k.unproject(rng.uniform(0, k.width), rng.uniform(0, k.height), z).cast<double>();
      }
      if (f.centre.z() < 0.35 || f.centre.z() > 0.55) continue;
      f.pixel = k.project(f.centre);
      f.pixRadius = k.fx * f.bound / f.centre.z();
      const double margin = 0.5 * f.pixRadius;
      if (f.pixel.x() < margin || f.pixel.x() > k.width - margin || f.pixel.y() < margin ||
          f.pixel.y() > k.height - margin)
        continue;
      bool ok = true;
      for (const Fruit& g : fruit) {
        // Bounding spheres may touch, never overlap; in the image a fruit keeps most of itself visible.
        ok = ok && (f.centre - g.centre).norm() >= f.bound + g.bound - 1e-9 &&
             (f.pixel - g.pixel).norm() >= 0.6 * (f.pixRadius + g.pixRadius);
      }
      if (!ok) continue;
      // The stem pole (first axis) faces the camera, so dimples show.
      const Vector3d pole = tilted(-f.centre, 0, 45 * kDeg, rng);
      const Vector3d second = randomPerpendicular(pole, rng);
      Matrix3d rot;
      rot << pole, second, pole.cross(second);
      if (!dimpled && ellipsoid) rot = randomRotation(rng);
      f.axes = rot * semi.asDiagonal();
      const int id = nextId++;
      if (!ellipsoid && !dimpled) {
        parts.push_back({Sphere{f.centre, r}, {id, ObjectKind::Fruit, "sphere"}});
      } else {
        const double dimple = dimpled ? rng.uniform(0.002, 0.004) : 0;
        const std::string shape = std::string(dimpled ? "dimpled " : "") + (ellipsoid ? "ellipsoid" : "sphere");
        parts.push_back({Ellipsoid{f.centre, f.axes, dimple}, {id, ObjectKind::Fruit, shape}});
      }
      fruit.push_back(f);
      break;
    }
  }
  return fruit;
}

// A leaf tangent to the front of a fruit, off its centre so most of the fruit
// stays visible, bent less than the fruit so it lies outside it.
BentLeaf tightLeaf(const Fruit& f, Rng& rng) {
  const Vector3d dir = tilted(-f.centre, 25 * kDeg, 55 * kDeg, rng);
  const Matrix3d inv = f.axes.inverse();
  const Vector3d surface = f.centre + dir / (inv * dir).norm();
  const Vector3d normal = (inv.transpose() * inv * (surface - f.centre)).normalized();
  BentLeaf l;
  l.centre = surface + rng.uniform(0.0005, 0.002) * normal;
  l.normal = normal;
  l.along = randomPerpendicular(normal, rng);
  // 2 x bound exceeds the largest curvature radius of a fruit with axis ratios <= 1.5.
  l.bendRadius = rng.uniform(std::max(0.05, 2 * f.bound), 0.2);
  l.convexTowardCamera = true;
  return l;
}

std::optional<BentLeaf> freeLeaf(const FruitSceneOptions& o, const std::vector<Fruit>& fruit, Rng& rng) {
  const CameraIntrinsics& k = o.camera.k;
  BentLeaf l;
  l.centre = k.unproject(rng.uniform(0, k.width), rng.uniform(0, k.height), rng.uniform(0.33, 0.7)).cast<double>();
  l.normal = tilted(-l.centre, 0, 70 * kDeg, rng);
  l.along = randomPerpendicular(l.normal, rng);
  l.bendRadius = rng.uniform(0.05, 0.2);
  l.convexTowardCamera = rng.uniform() < 0.5;
  const double bound = boundingSphere(l).radius;
  for (const Fruit& f : fruit) {
    if ((l.centre - f.centre).norm() < bound + f.bound) return std::nullopt;
    // A leaf in front of a fruit may cover its edge, not its middle.
    if (l.centre.z() < f.centre.z() && (k.project(l.centre) - f.pixel).norm() < f.pixRadius) return std::nullopt;
  }
  return l;
}

void placeLeaves(const FruitSceneOptions& o, std::vector<Fruit>& fruit, std::vector<ScenePart>& parts, int& nextId) {
  Rng rng = Rng::stream(o.seed, kLeaves);
  const int n = o.minLeaves + static_cast<int>(rng.below(static_cast<std::uint32_t>(o.maxLeaves - o.minLeaves + 1)));
  for (int i = 0; i < n; ++i) {
    const bool tight = rng.uniform() < o.tightLeafFraction;
    for (int attempt = 0; attempt < 100; ++attempt) {
      std::vector<std::size_t> bare;
      for (std::size_t j = 0; j < fruit.size(); ++j)
        if (!fruit[j].hasTightLeaf) bare.push_back(j);
      std::optional<BentLeaf> leaf;
      if (tight && !bare.empty()) {
        Fruit& host = fruit[bare[rng.below(static_cast<std::uint32_t>(bare.size()))]];
        leaf = tightLeaf(host, rng);
        const double bound = boundingSphere(*leaf).radius;
        for (const Fruit& g : fruit)
          if (&g != &host && (leaf->centre - g.centre).norm() < bound + g.bound) leaf.reset();
        if (leaf) host.hasTightLeaf = true;
      } else {
        leaf = freeLeaf(o, fruit, rng);
      }
      if (!leaf) continue;
      parts.push_back({*leaf, {nextId++, ObjectKind::Leaf, "leaf"}});
      break;
    }
  }
}

void placeBranches(const FruitSceneOptions& o, const std::vector<Fruit>& fruit, std::vector<ScenePart>& parts,
                   int& nextId) {
  const CameraIntrinsics& k = o.camera.k;
  Rng rng = Rng::stream(o.seed, kBranches);
  const int n = static_cast<int>(rng.below(static_cast<std::uint32_t>(o.maxBranches + 1)));
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const Vector3d mid =
          k.unproject(rng.uniform(0, k.width), rng.uniform(0, k.height), rng.uniform(0.4, 0.75)).cast<double>();
      const double phi = rng.uniform(0, 2 * kPi);
      const Vector3d dir = Vector3d(std::cos(phi), std::sin(phi), rng.uniform(-0.4, 0.4)).normalized();
      const Cylinder c{mid - 0.3 * dir, mid + 0.3 * dir, rng.uniform(0.003, 0.010)};
      bool clear = true;
      for (const Fruit& f : fruit) clear = clear && segmentDistance(f.centre, c.a, c.b) > f.bound + c.radius + 0.001;
      if (!clear) continue;
      parts.push_back({c, {nextId++, ObjectKind::Branch, "branch"}});
      break;
    }
  }
}

}  // namespace

std::vector<ScenePart> randomFruitScene(const FruitSceneOptions& o) {
  std::vector<ScenePart> parts;
  int nextId = 1;
  std::vector<Fruit> fruit = placeFruit(o, parts, nextId);
  placeLeaves(o, fruit, parts, nextId);
  placeBranches(o, fruit, parts, nextId);
  if (o.background) {
    Rng rng = Rng::stream(o.seed, kBackground);
    const Vector3d point(0, 0, rng.uniform(0.8, 1.0));
    parts.push_back({Plane{point, tilted(Vector3d(0, 0, -1), 0, 15 * kDeg, rng)},
                     {nextId++, ObjectKind::Background, "plane"}});
  }
  return parts;
}

RenderedScene renderFruitScene(const FruitSceneOptions& o) {
  return renderScene(randomFruitScene(o), o.camera, o.sensor, o.seed);
}

std::string objectsPathFor(const std::string& labelsPath) {
  return std::filesystem::path(labelsPath).replace_extension(".objects.json").string();
}

void writeRenderedScene(const RenderedScene& s, const std::string& depthPath, const std::string& labelsPath,
                        const std::string& intrinsicsPath) {
  if (!depthPath.empty()) writePngAtomically(depthPath, s.depthMm);
  if (!labelsPath.empty()) {
    writePngAtomically(labelsPath, s.labels);
    nlohmann::json objects = nlohmann::json::array();
    for (const SceneObject& obj : s.objects)
      objects.push_back({{"id", obj.id}, {"kind", objectKindName(obj.kind)}, {"shape", obj.shape}});
    writeFileAtomically(objectsPathFor(labelsPath), objects.dump(2) + "\n");
  }
  if (!intrinsicsPath.empty()) {
    const CameraIntrinsics& k = s.intrinsics;
    const nlohmann::json intr = {{"fx", k.fx},        {"fy", k.fy},         {"cx", k.cx},
                                 {"cy", k.cy},        {"width", k.width},   {"height", k.height},
                                 {"depth_unit_m", k.depthUnitM}};
    writeFileAtomically(intrinsicsPath, intr.dump(2) + "\n");
  }
}

}  // namespace orchard::convex
