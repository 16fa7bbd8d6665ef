#include "bench_scene.h"

#include <stdexcept>

#include "framework/rng.h"
#include "synth/orchard_scene.h"

namespace orchard::bench {

namespace {

OrchardSceneOptions zedScene() {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-spring");
  o.seed = 11;
  return o;
}

}  // namespace

std::shared_ptr<const PointCloud> zedCloudOrganized() {
  static const std::shared_ptr<const PointCloud> cloud =
      std::make_shared<const PointCloud>(renderOrchard(zedScene()).cloud);  // the camera's default: 1280x720, 90 deg
  return cloud;
}

std::shared_ptr<const PointCloud> zedCloud() {
  static const std::shared_ptr<const PointCloud> cloud = [] {
    OrchardSceneOptions o = zedScene();
    // The paper's ZED clouds have 777,600 points; a 1280x720 render loses sky
    // and dropout pixels, so render finer and cut to exactly that many.
    o.camera.width = 1440;
    o.camera.height = 810;
    SyntheticFrame f = renderOrchard(o);
    // Keep exactly kZedPoints finite points, chosen at random (seeded), in order.
    PointCloud out;
    const auto& pts = f.cloud.points;
    std::size_t finite = f.cloud.countFinite();
    if (finite < kZedPoints) throw std::runtime_error("benchmark scene has too few points");
    Rng rng(5);
    std::size_t need = kZedPoints;
    for (const auto& p : pts) {
      if (!p.allFinite()) continue;
      if (rng.uniform() * static_cast<double>(finite) < static_cast<double>(need)) {
        out.points.push_back(p);
        --need;
      }
      --finite;
    }
    out.setUnorganized();
    return std::make_shared<const PointCloud>(std::move(out));
  }();
  return cloud;
}

const char* const kStageKeys[6] = {"sample_size", "ransac_threshold", "t_p", "hole_angle", "coins_per_final", "t_o"};

ParamToggle::ParamToggle(const ParamSet& params, std::string key)
    : key_(std::move(key)), a_(params.value(key_)),
      b_(params.spec(key_).type == ParamType::Int ? a_ + 1 : a_ * 1.05) {}

void ParamToggle::next(ParamSet& params) {
  params.set(key_, flip_ ? a_ : b_);
  flip_ = !flip_;
}

}  // namespace orchard::bench
