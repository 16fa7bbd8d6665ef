// renderOrchard: one ray per pixel through the synthetic orchard, then the
// stereo artefacts, then ground truth in the ground frame.
#include <cmath>
#include <string>
#include <vector>

#include "framework/rng.h"
#include "synth/orchard_builder.h"
#include "synth/orchard_scene.h"
#include "synth/scene_geometry.h"
#include "synth/sensor_effects.h"

namespace orchard {

using namespace synth;

namespace {

// Slight per-pixel shading so colour is not flat per object (viewers, and any
// colour-based stage, should not find trivially uniform regions).
std::uint32_t shade(std::uint32_t rgb, Rng& rng) {
  const double f = rng.uniform(0.85, 1.15);
  auto ch = [&](int s) {
    const double v = static_cast<double>((rgb >> s) & 0xFF) * f;
    return static_cast<std::uint32_t>(v > 255 ? 255 : v) << s;
  };
  return ch(16) | ch(8) | ch(0);
}

}  // namespace

SyntheticFrame renderOrchard(const OrchardSceneOptions& options) {
  const OrchardWorld world = buildOrchardWorld(options);
  const VirtualCamera& cam = options.camera;
  const CameraRig& rig = world.rig;
  const SensorRays rays = SensorRays::of(cam);
  const int W = cam.width, H = cam.height;
  const std::size_t npix = static_cast<std::size_t>(W) * H;

  RangeImage img;
  img.resize(W, H);
  std::vector<std::uint8_t> labels(npix, 0);
  std::vector<std::uint32_t> rgb(npix, 0);
  std::vector<int> trunkHits(world.trees.size(), 0);
  std::vector<bool> trunkAtEdge(world.trees.size(), false);
  const Eigen::Vector3d n = world.scene.terrain.planeNormal();
  const std::uint64_t traceSeed = Rng::stream(options.seed, kTraceStream).next();
  const std::uint64_t colorSeed = Rng::stream(options.seed, kColorStream).next();
  const std::uint32_t soil = 0x82694B;
  TraceScratch scratch;
  // A full turn has no side border: its first and last columns are neighbours.
  const bool fullTurn = cam.spinning && cam.hfovDeg >= 360 - 1e-9;
  const int minHits = cam.spinning ? options.minVisibleReturns : options.minVisiblePixels;

  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const Eigen::Vector3d db = rays.rayBody(u, v);
      img.dir[i] = db.cast<float>();
      const Ray ray{rig.centre, rig.bodyToWorld * db};
      const Hit hit = world.scene.trace(ray, world.reach, Rng::stream(traceSeed, i).next(), scratch);
      if (hit.part == SynthLabel::None) continue;
      img.range[i] = static_cast<float>(hit.t);
      labels[i] = static_cast<std::uint8_t>(hit.part);
      Rng crng = Rng::stream(colorSeed, i);
      rgb[i] = shade(hit.prim < 0 ? soil : world.scene.prims[hit.prim].color, crng);
      if (hit.part == SynthLabel::Trunk && hit.t <= cam.maxRange) {
        // Trunk evidence for visibility: only the bare part below the canopy
        // (what the shadow-based detector relies on), height above the plane.
        const Primitive& p = world.scene.prims[hit.prim];
        const Eigen::Vector3d q = ray.origin + hit.t * ray.dir;
        if ((q - rig.foot).dot(n) < world.trees[p.tree].canopyBottom) ++trunkHits[p.tree];
        if ((u < 2 || u >= W - 2) && !fullTurn) trunkAtEdge[p.tree] = true;
      }
    }
  }

  applyStereoEffects(img, cam, Rng::stream(options.seed, kEffectsStream).next());

  SyntheticFrame frame;
  frame.cloud = rangeImageToCloud(img, cam.opticalFrame);
  for (std::size_t i = 0; i < npix; ++i)
    if (!std::isfinite(img.range[i])) rgb[i] = 0;
  frame.cloud.rgb = std::move(rgb);
  frame.cloud.source = "synth orchard " + options.layout.name + " seed " + std::to_string(options.seed);
  frame.labels = std::move(labels);

  // Cloud -> ground: p_g = R_pitch * p_body + (0, 0, height).
  Eigen::Matrix3d toGround = rig.bodyToGround;
  if (cam.opticalFrame) toGround = toGround * opticalToBodyRotation();
  frame.sensorToGround.linear() = toGround;
  frame.sensorToGround.translation() = Eigen::Vector3d(0, 0, rig.height);

  frame.truth.source = frame.cloud.source;
  const Eigen::Matrix3d worldToGround = rig.groundToWorld.transpose();
  for (std::size_t t = 0; t < world.trees.size(); ++t) {
    const TreeInfo& tree = world.trees[t];
    const Eigen::Vector3d g = worldToGround * (tree.base - rig.foot);
    TrunkTruth tt;
    tt.x = g.x();
    tt.y = g.y();
    tt.diameter = tree.diameter;
    // A trunk cut by the image's side border is not asked for: its shadow is
    // cut too, so no view-based detector (or annotator of this frame) can
    // place it; it is neither a miss nor, if detected, a false positive.
    tt.visible = std::hypot(g.x(), g.y()) <= cam.maxRange && trunkHits[t] >= minHits &&
                 !trunkAtEdge[t];
    frame.truth.trunks.push_back(tt);
    frame.trunkPixels.push_back(trunkHits[t]);
  }
  return frame;
}

}  // namespace orchard
