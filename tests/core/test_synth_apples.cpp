// Synthetic apple trees seen by the virtual RGB-D camera: determinism, exact
// truth (centres, depths, touching bunches), colours against the paper's
// decision functions, visibility consistent with the labels, sensor noise at
// its stated level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation/frame_truth.h"
#include "synth/apple_camera.h"
#include "synth/apple_tree.h"

using namespace orchard;

namespace {

// The paper's colour filter (Bulanon et al. 2002 as used in Biosystems Eng.
// 2016, Eq. 1-3), written out here rather than taken from core/apples.
bool paperRed(const cv::Vec3b& bgr) {
  const double s = double(bgr[0]) + bgr[1] + bgr[2];
  if (s <= 0) return false;
  const double r = bgr[2] / s, g = bgr[1] / s;
  return 0.09 * r - 0.11 * g > 0 && 0.12 * r - 0.06 * g > 0;
}

struct PassCount {
  long pass = 0, total = 0;
  double fraction() const { return total ? double(pass) / total : 0; }
};

// Pass counts of the colour filter by class: "red", "bicoloured", "green"
// (apples in the truth) and "leaf".
std::map<std::string, PassCount> colourPasses(const SyntheticAppleFrame& f) {
  std::map<std::string, PassCount> out;
  for (int v = 0; v < f.labels.rows; ++v)
    for (int u = 0; u < f.labels.cols; ++u) {
      const int l = f.labels.at<int>(v, u);
      std::string key;
      if (l > 0) key = f.truth[l - 1].kind;
      else if (l == kAppleLabelLeaf) key = "leaf";
      else continue;
      PassCount& p = out[key];
      p.pass += paperRed(f.frame.color.at<cv::Vec3b>(v, u));
      ++p.total;
    }
  return out;
}

AppleTreeOptions options(std::uint64_t seed, bool noise = true) {
  AppleTreeOptions o;
  o.seed = seed;
  o.camera.noise = noise;
  return o;
}

cv::Point pixelOf(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  const Eigen::Vector2d q = K.project(p);
  return {static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y()))};
}

// Depth of the first surface of a sphere along the ray through its centre.
double frontDepth(const AppleTruth& t) { return t.centre.z() * (1 - 0.5 * t.diameter / t.centre.norm()); }

}  // namespace

TEST(SynthApples, SameSeedSameFrameOtherSeedOtherScene) {
  const SyntheticAppleFrame a = renderAppleTree(options(5)), b = renderAppleTree(options(5));
  ASSERT_EQ(a.truth.size(), b.truth.size());
  EXPECT_EQ(cv::norm(a.frame.color, b.frame.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.frame.depth, b.frame.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  for (std::size_t i = 0; i < a.truth.size(); ++i) EXPECT_EQ(a.truth[i].centre, b.truth[i].centre);
  const SyntheticAppleFrame c = renderAppleTree(options(6));
  EXPECT_NE(a.truth.front().centre, c.truth.front().centre);
  EXPECT_GT(cv::norm(a.frame.depth, c.frame.depth, cv::NORM_L1), 0);
}

TEST(SynthApples, SceneHasTheAskedApplesInView) {
  const AppleTreeOptions o = options(1);
  const AppleScene s = buildAppleTree(o);
  const CameraIntrinsics K = appleCameraIntrinsics(o.camera);
  ASSERT_EQ(s.truth.size(), s.geometry.apples.size());
  std::map<std::string, int> kinds;
  for (const AppleTruth& t : s.truth) {
    ++kinds[t.kind];
    EXPECT_GE(t.diameter, o.minDiameter);
    EXPECT_LE(t.diameter, o.maxDiameter);
    EXPECT_GT(t.centre.z(), o.cameraDistance - o.fruitDepth - 0.1);
    EXPECT_LT(t.centre.z(), o.cameraDistance);
  }
  EXPECT_EQ(kinds["red"], o.redApples);
  EXPECT_EQ(kinds["bicoloured"], o.bicolouredApples);
  EXPECT_EQ(kinds["green"], o.greenApples);
  EXPECT_EQ(K.width, 640);
  EXPECT_EQ(K.height, 480);
  EXPECT_NEAR(K.fx, 320 / std::tan(28.5 * M_PI / 180), 1e-9);
}

TEST(SynthApples, BunchesTouchAndNoFruitInterpenetrate) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const AppleTreeOptions o = options(seed);
    const AppleScene s = buildAppleTree(o);
    const auto& A = s.geometry.apples;
    std::map<int, int> bunchSize;
    for (std::size_t i = 0; i < A.size(); ++i) {
      if (A[i].bunch >= 0) ++bunchSize[A[i].bunch];
      double nearestGap = 1e9;  // to another member of its bunch
      for (std::size_t j = 0; j < A.size(); ++j) {
        if (i == j) continue;
        const double gap = (A[i].centre - A[j].centre).norm() - A[i].radius - A[j].radius;
        EXPECT_GT(gap, -1e-6) << "seed " << seed << " apples " << i << ", " << j << " overlap";
        if (A[i].bunch >= 0 && A[j].bunch == A[i].bunch) nearestGap = std::min(nearestGap, gap);
      }
      if (A[i].bunch >= 0) {
        EXPECT_NEAR(nearestGap, 0, 1e-6) << "seed " << seed << " apple " << i;
      }
    }
    int inBunches = 0;
    for (const auto& [b, n] : bunchSize) {
      EXPECT_GE(n, 2);
      EXPECT_LE(n, 3);
      inBunches += n;
    }
    // round(0.35 * 12) + round(0.35 * 6) + round(0.35 * 5) = 4 + 2 + 2.
    EXPECT_EQ(inBunches, 8) << "seed " << seed;
  }
}

TEST(SynthApples, VisibilityBoxesAndLabelsAgree) {
  int full = 0, partial = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    const AppleTreeOptions o = options(seed);
    const AppleScene scene = buildAppleTree(o);
    const SyntheticAppleFrame f = renderAppleScene(scene, o.camera, o.seed);
    const CameraIntrinsics& K = f.frame.intrinsics;
    ASSERT_EQ(f.visiblePixels.size(), f.truth.size());
    ASSERT_LE(f.truth.size(), scene.truth.size());
    for (std::size_t k = 0; k < f.truth.size(); ++k) {
      const AppleTruth& t = f.truth[k];
      const cv::Mat mine = f.labels == static_cast<int>(k + 1);
      EXPECT_EQ(cv::countNonZero(mine), f.visiblePixels[k]);
      EXPECT_GE(f.visiblePixels[k], o.camera.minVisiblePixels);
      EXPECT_LE(f.visiblePixels[k], f.discPixels[k]);
      // The silhouette covers the fruit's solid angle, ~pi (r / |c|)^2, times
      // the pixels per steradian off-axis, f^2 / cos^3: pi f^2 r^2 |c| / z^3.
      const double rad = 0.5 * t.diameter, z = t.centre.z();
      const double expected = M_PI * K.fx * K.fx * rad * rad * t.centre.norm() / (z * z * z);
      EXPECT_NEAR(f.discPixels[k], expected, 0.05 * expected) << t.id;
      const bool isFull = f.visiblePixels[k] >= o.camera.fullVisible * f.discPixels[k];
      EXPECT_EQ(t.visibility, isFull ? AppleVisibility::Full : AppleVisibility::Partial) << t.id;
      (isFull ? full : partial)++;
      // The box is the hull of the labelled pixels.
      ASSERT_TRUE(t.box.has_value());
      const cv::Rect r = cv::boundingRect(mine);
      EXPECT_DOUBLE_EQ(t.box->u0, r.x - 0.5);
      EXPECT_DOUBLE_EQ(t.box->v0, r.y - 0.5);
      EXPECT_DOUBLE_EQ(t.box->u1, r.x + r.width - 0.5);
      EXPECT_DOUBLE_EQ(t.box->v1, r.y + r.height - 0.5);
      // A fully visible apple's centre projects onto its own pixels.
      if (isFull) {
        const cv::Point p = pixelOf(K, t.centre);
        ASSERT_TRUE(p.x >= 0 && p.y >= 0 && p.x < K.width && p.y < K.height) << t.id;
        EXPECT_EQ(f.labels.at<int>(p), static_cast<int>(k + 1)) << t.id;
        EXPECT_TRUE(t.box->contains(K.project(t.centre).x(), K.project(t.centre).y()));
      }
    }
    // Apples left out of the truth are (nearly) invisible.
    const int hidden = cv::countNonZero(f.labels == kAppleLabelHiddenApple);
    EXPECT_LT(hidden, o.camera.minVisiblePixels * static_cast<int>(scene.truth.size() - f.truth.size() + 1));
  }
  // Leaves and bunches hide some fruit, most stay fully visible.
  EXPECT_GT(partial, 5);
  EXPECT_GT(full, partial);
}

TEST(SynthApples, NoLeavesInFrontMeansMoreFullApples) {
  AppleTreeOptions o = options(2);
  const SyntheticAppleFrame dense = renderAppleTree(o);
  o.leafDensity = 0;
  o.occludedFraction = 0;
  const SyntheticAppleFrame bare = renderAppleTree(o);
  auto fullCount = [](const SyntheticAppleFrame& f) {
    return std::count_if(f.truth.begin(), f.truth.end(),
                         [](const AppleTruth& t) { return t.visibility == AppleVisibility::Full; });
  };
  EXPECT_GT(fullCount(bare), fullCount(dense) + 2);
  EXPECT_EQ(cv::countNonZero(bare.labels == kAppleLabelLeaf), 0);
}

TEST(SynthApples, DepthAtTheCentrePixelIsTheFruitsFront) {
  for (bool noise : {false, true}) {
    int checked = 0, within = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
      const AppleTreeOptions o = options(seed, noise);
      const SyntheticAppleFrame f = renderAppleTree(o);
      const CameraIntrinsics& K = f.frame.intrinsics;
      for (const AppleTruth& t : f.truth) {
        if (t.visibility != AppleVisibility::Full) continue;
        const cv::Point p = pixelOf(K, t.centre);
        const double z = f.frame.depth.at<std::uint16_t>(p) * K.depthUnitM, want = frontDepth(t);
        ++checked;
        // Without noise: exact up to the mm quantisation and the centre's
        // sub-pixel offset; with it, 4 sigma. Never the centre depth itself.
        const double tol = noise ? 4 * appleDepthSigma(o.camera, want) + 0.001 : 0.0012;
        if (std::abs(z - want) <= tol) ++within;
        else if (!noise) ADD_FAILURE() << t.id << " depth " << z << " want " << want;
      }
    }
    ASSERT_GT(checked, 20);
    // With noise a centre pixel may still lose its depth (registration shadow of
    // a nearer leaf, random dropout), rarely.
    EXPECT_GE(within, noise ? 0.9 * checked : checked) << "noise " << noise;
  }
}

TEST(SynthApples, DepthNoiseHasTheStatedSigma) {
  AppleTreeOptions o = options(4);
  const SyntheticAppleFrame clean = renderAppleTree(options(4, false)), noisy = renderAppleTree(o);
  std::vector<double> e;  // residual / sigma on smooth surfaces
  long appleZero = 0, applePixels = 0, flying = 0, valid = 0;
  for (int v = 1; v + 1 < clean.labels.rows; ++v)
    for (int u = 1; u + 1 < clean.labels.cols; ++u) {
      const double zc = clean.frame.depth.at<std::uint16_t>(v, u) * 0.001;
      const double zn = noisy.frame.depth.at<std::uint16_t>(v, u) * 0.001;
      if (noisy.labels.at<int>(v, u) > 0) {
        ++applePixels;
        appleZero += zn == 0;
      }
      if (zc == 0 || zn == 0) continue;
      ++valid;
      const double s = appleDepthSigma(o.camera, zc);
      if (std::abs(zn - zc) > 0.03 + 6 * s) ++flying;  // only mixed pixels are this far off
      double jump = 0;
      for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        jump = std::max(jump, std::abs(clean.frame.depth.at<std::uint16_t>(v + dv, u + du) * 0.001 - zc));
      if (jump < 0.005) e.push_back((zn - zc) / s);
    }
  ASSERT_GT(e.size(), 10000u);
  std::sort(e.begin(), e.end());
  // Robust sigma from the interquartile range (mm quantisation adds ~10 %).
  const double sigma = (e[3 * e.size() / 4] - e[e.size() / 4]) / 1.349;
  EXPECT_GT(sigma, 0.85);
  EXPECT_LT(sigma, 1.3);
  EXPECT_NEAR(e[e.size() / 2], 0, 0.15);
  // Rims and registration shadows lose depth, but most of each fruit keeps it.
  EXPECT_GT(appleZero, applePixels / 200);
  EXPECT_LT(appleZero, applePixels / 8);
  // Flying pixels exist at depth edges, and stay a small minority.
  EXPECT_GT(flying, 100);
  EXPECT_LT(flying, valid / 20);
}

TEST(SynthApples, ColoursSitWhereThePapersFilterExpects) {
  std::map<std::string, PassCount> all;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    for (const auto& [k, p] : colourPasses(renderAppleTree(options(seed)))) {
      all[k].pass += p.pass;
      all[k].total += p.total;
    }
  }
  for (const char* k : {"red", "bicoloured", "green", "leaf"}) ASSERT_GT(all[k].total, 5000) << k;
  EXPECT_GT(all["red"].fraction(), 0.95);
  // Bicoloured: the blush passes, the yellow-green ground colour does not.
  EXPECT_GT(all["bicoloured"].fraction(), 0.25);
  EXPECT_LT(all["bicoloured"].fraction(), 0.85);
  EXPECT_LT(all["green"].fraction(), 0.02);
  EXPECT_LT(all["leaf"].fraction(), 0.01);
}

TEST(SynthApples, ShadingVariesTheColourOfAFruit) {
  // Illumination must vary within and between fruit (a flat colour would make
  // any colour threshold trivially right): brightness spread on red pixels.
  const SyntheticAppleFrame f = renderAppleTree(options(1));
  std::vector<int> sums;
  for (int v = 0; v < f.labels.rows; ++v)
    for (int u = 0; u < f.labels.cols; ++u) {
      const int l = f.labels.at<int>(v, u);
      if (l > 0 && f.truth[l - 1].kind == "red") {
        const cv::Vec3b c = f.frame.color.at<cv::Vec3b>(v, u);
        sums.push_back(c[0] + c[1] + c[2]);
      }
    }
  ASSERT_GT(sums.size(), 5000u);
  std::sort(sums.begin(), sums.end());
  EXPECT_GT(sums[sums.size() * 95 / 100], 1.8 * sums[sums.size() * 5 / 100]);
}

// (Render time is a benchmark, not a test: BM_RenderAppleTree640 in
// tests/bench/bench_io.cpp.)
TEST(SynthApples, HdCameraSeesTheSameFruitInMorePixels) {
  AppleTreeOptions o = options(7);
  const SyntheticAppleFrame f = renderAppleTree(o);
  // The same scene seen by the 1280x720 camera.
  const SyntheticAppleFrame hd = renderAppleScene(buildAppleTree(o), AppleCamera::hd720(), o.seed);
  EXPECT_EQ(hd.frame.color.cols, 1280);
  EXPECT_EQ(hd.frame.depth.rows, 720);
  EXPECT_EQ(hd.frame.intrinsics.width, 1280);
  EXPECT_EQ(f.frame.color.type(), CV_8UC3);
  EXPECT_EQ(f.frame.depth.type(), CV_16UC1);
  // The same fruit in more pixels (fx 834 instead of 589).
  ASSERT_FALSE(f.truth.empty());
  bool compared = false;
  for (std::size_t i = 0; i < hd.truth.size(); ++i)
    if (hd.truth[i].id == f.truth.front().id) {
      EXPECT_NEAR(hd.discPixels[i], f.discPixels.front() * std::pow(hd.frame.intrinsics.fx / f.frame.intrinsics.fx, 2),
                  0.05 * hd.discPixels[i]);
      compared = true;
    }
  EXPECT_TRUE(compared);
}

#ifdef ORCHARD_CLI
TEST(SynthApples, CliWritesTheFrameAndItsTruth) {
  const std::string dir = ::testing::TempDir() + "/synth_apples_cli";
  std::filesystem::remove_all(dir);
  const std::string cmd = std::string(ORCHARD_CLI) + " synth apples --seed 3 --out " + dir + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const SyntheticAppleFrame f = renderAppleTree(options(3));
  // PNG is lossless: the files are the frame, bit for bit.
  const cv::Mat c = cv::imread(dir + "/apples_s3_C.png", cv::IMREAD_UNCHANGED);
  const cv::Mat d = cv::imread(dir + "/apples_s3_D_depth_u16.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(d.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(c, f.frame.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(d, f.frame.depth, cv::NORM_INF), 0);
  const FrameTruth truth = loadFrameTruth(sidecarPathFor(dir + "/apples_s3_C.png"));
  EXPECT_EQ(truth.frame, "apples_s3_C.png");
  ASSERT_EQ(truth.apples.size(), f.truth.size());
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    EXPECT_EQ(truth.apples[i].id, f.truth[i].id);
    // Sidecars keep millimetres: each coordinate within half of one.
    EXPECT_LE((truth.apples[i].centre - f.truth[i].centre).cwiseAbs().maxCoeff(), 0.0005);
    EXPECT_EQ(truth.apples[i].visibility, f.truth[i].visibility);
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/intrinsics.json"));
  // Another camera into the same folder is refused, not mixed.
  const std::string hd = std::string(ORCHARD_CLI) + " synth apples --hd --out " + dir + " > /dev/null 2>&1";
  EXPECT_NE(std::system(hd.c_str()), 0);
}
#endif
