// Touching fruit (the bunches of the synthetic apple trees): the 3 mm Euclidean
// clustering usually separates them already -- the camera loses depth on both
// rims where they touch -- so they reach the merge stage as two clusters whose
// spheres touch, r_i + r_j = |c_i - c_j| up to the fit's noise. The paper's
// literal merge rule (r_i + r_j > |c_i - c_j|) then joins about half of the
// pairs at random and one of the two fruits is lost; the default merge margin
// keeps them apart while the pieces of one fruit (whose spheres nearly
// coincide) still merge.
#include <gtest/gtest.h>

#include <cmath>

#include "apples/apple_batch.h"
#include "apples/apple_eval.h"
#include "apples/apple_sphere.h"
#include "framework/rng.h"
#include "synth/apple_camera.h"

using namespace orchard;
using namespace orchard::apples;

namespace {

// Points on the camera-facing cap of a sphere (camera at the origin).
IndexList addCap(PointCloud& c, const Eigen::Vector3d& centre, double r, int n, Rng& rng) {
  IndexList idx;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d(rng.uniform(-1, 1), rng.uniform(-1, 1), -rng.uniform(0.3, 1));
    const Eigen::Vector3d p = centre + r * d.normalized();
    idx.push_back(static_cast<std::uint32_t>(c.points.size()));
    c.points.push_back(p.cast<float>());
  }
  c.setUnorganized();
  return idx;
}

Sphere sphereAt(const Eigen::Vector3d& centre, double r) {
  Sphere s;
  s.centre = centre;
  s.radius = r;
  s.inliers = 100;
  s.valid = true;
  return s;
}

AppleCluster clusterOf(IndexList idx, int parent) {
  AppleCluster a;
  a.indices = std::move(idx);
  a.parent = parent;
  return a;
}

// Pairs of touching red apples laid out on a grid across the view of the
// default Kinect-like camera (noise, flying pixels, rim dropouts, IR shadow),
// at the synthetic trees' distances and sizes, the second fruit of each pair
// placed as the tree builder places a bunch's fruit (mostly sideways and down,
// centre distance exactly r_1 + r_2).
AppleScene touchingPairs(std::uint64_t seed, const CameraIntrinsics& k) {
  AppleScene scene;
  Rng rng(seed);
  const int cols = 4, rows = 3;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      const double z = rng.uniform(0.8, 1.05);
      const double r1 = 0.5 * rng.uniform(0.06, 0.09), r2 = 0.5 * rng.uniform(0.06, 0.09);
      Eigen::Vector3d d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      d.z() *= 0.4;
      if (d.y() < 0) d.y() *= 0.5;
      d.normalize();
      const Eigen::Vector3d mid =
          k.unproject((col + 0.5) * k.width / cols, (row + 0.5) * k.height / rows, z).cast<double>();
      const Eigen::Vector3d c1 = mid - 0.5 * (r1 + r2) * d, c2 = c1 + (r1 + r2) * d;
      for (const auto& [c, r] : {std::pair{c1, r1}, std::pair{c2, r2}}) {
        AppleSceneGeometry::Apple a;
        a.centre = c;
        a.radius = r;
        const double red = rng.uniform(120, 175), stripe = std::min(230.0, 1.2 * red);
        a.base = {red, 0.2 * red, 0.17 * red};
        a.blush = {stripe, 0.34 * stripe, 0.18 * stripe};
        a.blushShare = 0.45;
        a.pattern = static_cast<std::uint32_t>(rng.next());
        a.bunch = row * cols + col;
        scene.geometry.apples.push_back(a);
        AppleTruth t;
        t.id = "apple-" + std::to_string(scene.truth.size());
        t.kind = "red";
        t.centre = c;
        t.diameter = 2 * r;
        scene.truth.push_back(t);
      }
    }
  return scene;
}

}  // namespace

TEST(AppleMerge, TouchingFruitWithNoisySpheresStayApartPiecesOfOneFruitMerge) {
  PointCloud c;
  Rng rng(5);
  // Two touching fruits of 70 mm, their fitted spheres 2 mm too large each
  // (overlap 4 mm: the fit noise seen on the synthetic trees' bunches).
  const IndexList a = addCap(c, {-0.035, 0, 1}, 0.035, 400, rng), b = addCap(c, {0.035, 0, 1}, 0.035, 400, rng);
  const std::vector<Sphere> touching{sphereAt({-0.035, 0, 1}, 0.037), sphereAt({0.035, 0, 1}, 0.037)};
  EXPECT_EQ(mergeApples(c, {clusterOf(a, 0), clusterOf(b, 1)}, touching, MergeParams{}, SphereFitParams{}, nullptr)
                .size(),
            2u);
  // The paper's literal rule (margin 0) joins them.
  MergeParams literal;
  literal.margin = 0;
  EXPECT_EQ(mergeApples(c, {clusterOf(a, 0), clusterOf(b, 1)}, touching, literal, SphereFitParams{}, nullptr).size(),
            1u);
  // Two halves of one fruit cut by a leaf: their spheres nearly coincide
  // (overlap ~ a diameter), so they still merge.
  const IndexList left = addCap(c, {0.2, 0, 1}, 0.035, 300, rng), right = addCap(c, {0.2, 0, 1}, 0.035, 300, rng);
  const std::vector<Sphere> halves{sphereAt({0.19, 0, 1.002}, 0.033), sphereAt({0.21, 0, 0.998}, 0.036)};
  EXPECT_EQ(
      mergeApples(c, {clusterOf(left, 0), clusterOf(right, 1)}, halves, MergeParams{}, SphereFitParams{}, nullptr).size(),
      1u);
}

TEST(ApplesOnTouchingPairs, BothFruitsOfEveryRenderedTouchingPairAreFound) {
  const AppleCamera camera;
  const CameraIntrinsics k = appleCameraIntrinsics(camera);
  const ParamSet params = applePipeline().defaultParams();
  int truths = 0, found = 0, pairs = 0, pairsBothFound = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const AppleScene scene = touchingPairs(seed, k);
    const SyntheticAppleFrame s = renderAppleScene(scene, camera, seed);
    ASSERT_EQ(s.truth.size(), scene.truth.size());
    AppleFrame frame;
    frame.setRgbd(std::make_shared<const RgbdFrame>(s.frame));
    applePipeline().run(params, frame);
    const auto dets = detectedApples(frame);
    const AppleEvaluation e = evaluateApples(dets, s.truth);
    std::vector<int> matchOf(s.truth.size(), -1);
    for (const auto& m : e.matches) matchOf[static_cast<std::size_t>(m.truth)] = m.detection;
    for (std::size_t t = 0; t < s.truth.size(); ++t) {
      ++truths;
      if (matchOf[t] < 0) {
        ADD_FAILURE() << "seed " << seed << " " << s.truth[t].id << " (pair " << t / 2 << ") not found";
        continue;
      }
      ++found;
      const Eigen::Vector3d d = dets[static_cast<std::size_t>(matchOf[t])].centre - s.truth[t].centre;
      EXPECT_LT(d.cwiseAbs().maxCoeff(), 0.010) << "seed " << seed << " " << s.truth[t].id << ": " << d.transpose();
    }
    for (std::size_t t = 0; t + 1 < s.truth.size(); t += 2) {
      ++pairs;
      pairsBothFound += matchOf[t] >= 0 && matchOf[t + 1] >= 0;
    }
  }
  std::printf("touching pairs: %d of %d with both fruits found; %d of %d fruits\n", pairsBothFound, pairs, found,
              truths);
  EXPECT_EQ(found, truths);
}
