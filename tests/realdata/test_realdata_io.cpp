// Loading the real recordings in ../shared/data. Expected numbers come from
// the folders' README.md files (counts, bounds, organisation, fields).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "framework/errors.h"
#include "io/cloud_io.h"
#include "realdata.h"

using namespace orchard;

namespace {

struct Bounds {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
};
Bounds boundsOf(const PointCloud& c) {
  Bounds b;
  for (const auto& p : c.points) {
    if (!p.allFinite()) continue;
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

// The cloud's bounding box equals the README's figures within tol.
void expectBounds(const PointCloud& c, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float tol) {
  const Bounds b = boundsOf(c);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.lo[k], lo[k], tol) << "axis " << k;
    EXPECT_NEAR(b.hi[k], hi[k], tol) << "axis " << k;
  }
}

void expectLazRefused(const std::string& path) {
  try {
    loadCloud(path);
    ADD_FAILURE() << "LAZ file was not refused: " << path;
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("LAZ-compressed"), std::string::npos) << m;
    EXPECT_NE(m.find("laszip -i in.laz -o out.las"), std::string::npos) << m;
    EXPECT_NE(m.find("pdal translate"), std::string::npos) << m;
  }
}

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("orchard_rd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST(RealDataIo, PinePlotPcdLoadsWithReadmeCountAndBounds) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const auto t0 = std::chrono::steady_clock::now();
  const PointCloud c = loadCloud(dir + "/pine_plot.pcd");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("pine_plot.pcd (114,024 points) loaded in %.4f s\n", s);
  RecordProperty("load_seconds", std::to_string(s));
  ASSERT_EQ(c.size(), 114024u);
  EXPECT_EQ(c.countFinite(), c.size());
  EXPECT_FALSE(c.isOrganized());
  EXPECT_FALSE(c.hasColor());
  EXPECT_FALSE(c.hasIntensity());
  // README: x, y in [0.0001, 9.9998] m; z in [49.0418, 69.3673] m.
  expectBounds(c, {0.0001f, 0.0001f, 49.0418f}, {9.9998f, 9.9998f, 69.3673f}, 1e-4f);
}

TEST(RealDataIo, PinePlotSurvivesLasAndCompressedPcdRoundTrips) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud c = loadCloud(dir + "/pine_plot.pcd");
  writeLas(c, scratch("pine_plot.las"), 0.0001);  // the original LAZ's scale
  savePcd(c, scratch("pine_plot.pcd"), "binary_compressed");
  const PointCloud las = loadCloud(scratch("pine_plot.las"));
  const PointCloud pcd = loadCloud(scratch("pine_plot.pcd"));
  ASSERT_EQ(las.size(), c.size());
  ASSERT_EQ(pcd.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_LT((las.points[i] - c.points[i]).cwiseAbs().maxCoeff(), 6e-5f) << i;
    ASSERT_EQ(pcd.points[i], c.points[i]) << i;
  }
}

TEST(RealDataIo, SinglePinePcdLoads) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud c = loadCloud(dir + "/pine.pcd");
  ASSERT_EQ(c.size(), 73851u);
  const Bounds b = boundsOf(c);
  // README: x, y in about +-1.25 m; z -0.22 ... 19.94 m.
  EXPECT_GT(b.lo.x(), -1.5f);
  EXPECT_LT(b.hi.x(), 1.5f);
  EXPECT_NEAR(b.lo.z(), -0.22, 0.01);
  EXPECT_NEAR(b.hi.z(), 19.94, 0.01);
}

TEST(RealDataIo, DbhSliceAsciiPcdKeepsIntensity) {
  ORCHARD_REQUIRE_DATA(dir, "lidr-dbh-slice");
  const PointCloud c = loadCloud(dir + "/dbh.pcd");
  ASSERT_EQ(c.size(), 1369u);
  ASSERT_TRUE(c.hasIntensity());
  // README: x 101.101-101.695, y 151.869-152.748, z 4.129-4.227; intensity up to 78.
  expectBounds(c, {101.101f, 151.869f, 4.129f}, {101.695f, 152.748f, 4.227f}, 2e-3f);
  EXPECT_FLOAT_EQ(*std::max_element(c.intensity.begin(), c.intensity.end()), 78.0f);
  EXPECT_FLOAT_EQ(c.intensity[0], 23.0f);  // first data line: 101.102 152.747 4.131 23
}

TEST(RealDataIo, LazFilesAreRefusedWithConversionAdvice) {
  ORCHARD_REQUIRE_DATA(dbh, "lidr-dbh-slice");
  ORCHARD_REQUIRE_DATA(pine, "treels-tls-pine");
  expectLazRefused(dbh + "/dbh.laz");
  expectLazRefused(pine + "/pine_plot.laz");
  expectLazRefused(pine + "/pine.laz");
  // Also when read directly as LAS: the header's compression bit decides.
  EXPECT_THROW(readLas(dbh + "/dbh.laz"), IoError);
}

TEST(RealDataIo, PclOrganizedColourScenesKeepWidthHeightAndRgb) {
  ORCHARD_REQUIRE_DATA(dir, "pcl-testdata");
  for (const char* name : {"table_scene_mug_stereo_textured.pcd",
                           "grabber_frame/frame_20121214T142255.814212.pcd"}) {
    SCOPED_TRACE(name);
    const PointCloud c = loadCloud(dir + "/" + name);
    ASSERT_EQ(c.size(), 307200u);
    EXPECT_EQ(c.width, 640u);
    EXPECT_EQ(c.height, 480u);
    EXPECT_TRUE(c.isOrganized());
    ASSERT_TRUE(c.hasColor());
    // A stereo/RGB-D frame has pixels without depth (NaN) and real points.
    EXPECT_GT(c.countFinite(), 0u);
    EXPECT_LT(c.countFinite(), c.size());
    std::size_t coloured = 0;
    for (auto v : c.rgb) coloured += v != 0;
    EXPECT_GT(coloured, c.size() / 2);
  }
}

TEST(RealDataIo, PclSmallCloudsLoad) {
  ORCHARD_REQUIRE_DATA(dir, "pcl-testdata");
  const PointCloud milk = loadCloud(dir + "/milk_color.pcd");
  EXPECT_EQ(milk.size(), 13704u);
  EXPECT_FALSE(milk.isOrganized());
  EXPECT_TRUE(milk.hasColor());
  const PointCloud lamp = loadCloud(dir + "/lamppost.pcd");
  EXPECT_EQ(lamp.size(), 1771u);
  EXPECT_FALSE(lamp.hasColor());
  EXPECT_EQ(lamp.points[0], Eigen::Vector3f(-10, 0, 0));  // first data line "-10 0 0"
}
