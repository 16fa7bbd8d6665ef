// The apple pipeline on the synthetic apple trees, at its defaults: the
// issue's target -- fully visible red apples found at >= 95 % with centre
// errors below 10 mm per axis -- over several seeds the pipeline was not
// tuned on one by one.
#include <gtest/gtest.h>

#include <cmath>

#include "apples/apple_batch.h"
#include "apples/apple_eval.h"
#include "synth/apple_camera.h"

using namespace orchard;
using namespace orchard::apples;

TEST(ApplesOnSyntheticTrees, FullyVisibleRedApplesAreFoundWithCentresWithinTenMillimetres) {
  int redFull = 0, found = 0;
  double worst = 0;
  const ParamSet params = applePipeline().defaultParams();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    AppleTreeOptions o;
    o.seed = seed;
    const SyntheticAppleFrame s = renderAppleTree(o);
    AppleFrame frame;
    frame.setRgbd(std::make_shared<const RgbdFrame>(s.frame));
    applePipeline().run(params, frame);
    // All apples take part in the matching (a detection of a green apple is
    // not a false positive of a red one); the target is read off the red,
    // fully visible ones.
    const AppleEvaluation e = evaluateApples(detectedApples(frame), s.truth);
    std::vector<int> matchOf(s.truth.size(), -1);
    for (const auto& m : e.matches) matchOf[static_cast<std::size_t>(m.truth)] = m.detection;
    const auto dets = detectedApples(frame);
    for (std::size_t t = 0; t < s.truth.size(); ++t) {
      const AppleTruth& truth = s.truth[t];
      if (truth.kind != "red" || truth.visibility != AppleVisibility::Full) continue;
      ++redFull;
      if (matchOf[t] < 0) continue;
      ++found;
      const Eigen::Vector3d d = dets[static_cast<std::size_t>(matchOf[t])].centre - truth.centre;
      worst = std::max(worst, d.cwiseAbs().maxCoeff());
      EXPECT_LT(d.cwiseAbs().maxCoeff(), 0.010) << "seed " << seed << " apple " << truth.id << ": " << d.transpose();
    }
  }
  ASSERT_GE(redFull, 20);  // enough fruit for the rate to mean something
  const double tpr = static_cast<double>(found) / redFull;
  EXPECT_GE(tpr, 0.95) << found << " of " << redFull;
  RecordProperty("red_full_tpr", std::to_string(tpr));
  RecordProperty("worst_axis_error_mm", std::to_string(worst * 1000));
  std::printf("fully visible red apples: %d of %d found (%.1f %%), worst centre error per axis %.1f mm\n", found,
              redFull, 100.0 * tpr, worst * 1000);
}
