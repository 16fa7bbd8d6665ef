#pragma once
// Small synthetic trunk frames with their exact ground truth, shared by the
// widget tests (rendered once per test binary).
#include <memory>
#include <string>
#include <vector>

#include "synth/orchard_scene.h"
#include "trunks/trunk_batch.h"

namespace orchard::gui::testing {

// Two frames (seeds 3 and 4, a 640 x 360 camera): a dataset to score and sweep.
inline const std::vector<orchard::trunks::TrunkBatchInput>& smallDataset() {
  static const auto inputs = [] {
    std::vector<orchard::trunks::TrunkBatchInput> v;
    for (std::uint64_t seed : {3u, 4u}) {
      orchard::OrchardSceneOptions o;
      o.seed = seed;
      o.camera.width = 640;
      o.camera.height = 360;
      orchard::SyntheticFrame f = orchard::renderOrchard(o);
      v.push_back({"seed" + std::to_string(seed), std::make_shared<const orchard::PointCloud>(std::move(f.cloud)),
                   f.truth});
    }
    return v;
  }();
  return inputs;
}

}  // namespace orchard::gui::testing
