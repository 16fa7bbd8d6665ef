// Stereo inputs: the naming rules, the three calibration formats and their
// errors, rectification of a pair whose right camera is rotated, and
// disparity to points.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/errors.h"
#include "stereo/stereo_calibration.h"
#include "stereo/stereo_files.h"
#include "stereo/stereo_input.h"
#include "test_temp.h"

namespace fs = std::filesystem;
using namespace orchard;
using namespace orchard::stereo;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = orchard::testing::scratchDir("orchard_stereo_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void touchImage(const fs::path& p, cv::Size size = {64, 48}, int type = CV_8UC3) {
  fs::create_directories(p.parent_path());
  ASSERT_TRUE(cv::imwrite(p.string(), cv::Mat(size, type, cv::Scalar::all(100))));
}
void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StereoFiles, NamingRulesFindThePartnerOfEachLayout) {
  EXPECT_EQ(firstImageLayout("/d/i3_ref.png"), StereoLayout::Iscc);
  EXPECT_EQ(partnerOf("/d/i3_ref.png", StereoLayout::Iscc), "/d/i3_tar.png");
  EXPECT_EQ(partnerOf("/d/cones_image_02.png", StereoLayout::Middlebury2003), "/d/cones_image_06.png");
  EXPECT_EQ(partnerOf("/d/im2.png", StereoLayout::Middlebury2003), "/d/im6.png");
  EXPECT_EQ(partnerOf("/d/im0.png", StereoLayout::Middlebury2014), "/d/im1.png");
  EXPECT_EQ(firstImageLayout("/k/training/image_2/000012_10.png"), StereoLayout::Kitti);
  EXPECT_EQ(partnerOf("/k/training/image_2/000012_10.png", StereoLayout::Kitti), "/k/training/image_3/000012_10.png");
  EXPECT_EQ(partnerOf("/k/training/image_0/000012_10.png", StereoLayout::Kitti), "/k/training/image_1/000012_10.png");
  EXPECT_EQ(partnerOf("/d/run1_Left_07.jpg", StereoLayout::LeftRight), "/d/run1_Right_07.jpg");
  EXPECT_EQ(partnerOf("/d/left/0007.png", StereoLayout::LeftRight), "/d/right/0007.png");
  // Partners, masks and disparity maps are not frames.
  for (const char* p : {"/d/i3_tar.png", "/d/i3_ref_r_b.png", "/d/i3_ref_r.png", "/d/i3_ref_C_c_c.png",
                        "/d/cones_image_06.png", "/d/cones_disp_02.png", "/d/left_mask.png", "/d/scene.pcd",
                        "/k/training/image_3/000012_10.png", "/d/right.png"})
    EXPECT_FALSE(firstImageLayout(p).has_value()) << p;
}

TEST(StereoFiles, FindsTruthBesideAnIsccPairAndNamesAMissingPartner) {
  const fs::path d = tempDir("iscc");
  touchImage(d / "i1_ref.png");
  EXPECT_NE(errorOf([&] { findStereoFiles((d / "i1_ref.png").string()); }).find("i1_tar.png"), std::string::npos);
  touchImage(d / "i1_tar.png");
  touchImage(d / "i1_ref_r_b.png", {64, 48}, CV_8U);
  touchImage(d / "disparity_maps" / "i1_tar_d.png", {64, 48}, CV_8U);
  const StereoFiles f = findStereoFiles((d / "i1_ref.png").string());
  EXPECT_EQ(f.right, (d / "i1_tar.png").string());
  EXPECT_EQ(f.leftMask, (d / "i1_ref_r_b.png").string());
  EXPECT_TRUE(f.rightMask.empty());
  EXPECT_EQ(f.rightDisparity, (d / "disparity_maps" / "i1_tar_d.png").string());
  // An unrelated name needs its partner named.
  touchImage(d / "photo.png");
  EXPECT_NE(errorOf([&] { findStereoFiles((d / "photo.png").string()); }).find("naming rule"), std::string::npos);
  EXPECT_EQ(findStereoFiles((d / "photo.png").string(), (d / "i1_tar.png").string()).right, (d / "i1_tar.png").string());
}

TEST(StereoInput, MismatchedSizesAndUnreadableImagesNameTheFile) {
  const fs::path d = tempDir("sizes");
  touchImage(d / "a_left.png", {64, 48});
  touchImage(d / "a_right.png", {60, 48});
  const std::string msg = errorOf([&] { loadStereoInput((d / "a_left.png").string()); });
  EXPECT_NE(msg.find("a_right.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("60x48"), std::string::npos) << msg;
  writeText(d / "b_left.png", "not a png");
  touchImage(d / "b_right.png");
  EXPECT_NE(errorOf([&] { loadStereoInput((d / "b_left.png").string()); }).find("b_left.png"), std::string::npos);
  // Grey images are read as colour.
  touchImage(d / "c_left.png", {64, 48}, CV_8U);
  touchImage(d / "c_right.png", {64, 48}, CV_8U);
  EXPECT_EQ(loadStereoInput((d / "c_left.png").string()).left.type(), CV_8UC3);
}

TEST(StereoCalibration, ReadsMiddleburyKittiAndOpenCvForms) {
  const fs::path d = tempDir("calib");
  writeText(d / "calib.txt",
            "cam0=[3979.911 0 1244.772; 0 3979.911 1019.507; 0 0 1]\ncam1=[3979.911 0 1369.115; 0 3979.911 "
            "1019.507; 0 0 1]\ndoffs=124.343\nbaseline=193.001\nwidth=2964\nheight=1988\nndisp=270\n");
  const StereoCalibration m = readStereoCalibration((d / "calib.txt").string());
  EXPECT_DOUBLE_EQ(m.focal, 3979.911);
  EXPECT_NEAR(m.baseline, 0.193001, 1e-9);
  EXPECT_DOUBLE_EQ(m.doffs, 124.343);
  EXPECT_FALSE(m.needsRectification);

  writeText(d / "000000.txt",
            "P0: 7.215377e+02 0 6.095593e+02 0 0 7.215377e+02 1.728540e+02 0 0 0 1 0\n"
            "P1: 7.215377e+02 0 6.095593e+02 -3.875744e+02 0 7.215377e+02 1.728540e+02 0 0 0 1 0\n"
            "P2: 7.215377e+02 0 6.095593e+02 4.485728e+01 0 7.215377e+02 1.728540e+02 2.163791e-01 0 0 1 2.745884e-03\n"
            "P3: 7.215377e+02 0 6.095593e+02 -3.395242e+02 0 7.215377e+02 1.728540e+02 2.199936e+00 0 0 1 2.729905e-03\n");
  const StereoCalibration k = readStereoCalibration((d / "000000.txt").string());
  EXPECT_NEAR(k.baseline, (44.85728 + 339.5242) / 721.5377, 1e-6);  // ~0.533 m
  EXPECT_NEAR(readStereoCalibration((d / "000000.txt").string(), "0-1").baseline, 387.5744 / 721.5377, 1e-6);

  {
    cv::FileStorage fsw((d / "rig.yaml").string(), cv::FileStorage::WRITE);
    fsw << "K1" << cv::Mat(cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1)) << "D1" << cv::Mat::zeros(1, 5, CV_64F)
        << "K2" << cv::Mat(cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1)) << "D2" << cv::Mat::zeros(1, 5, CV_64F)
        << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat(cv::Vec3d(-120, 0, 0)) << "units" << "mm";
  }
  const StereoCalibration o = readStereoCalibration((d / "rig.yaml").string());
  EXPECT_TRUE(o.needsRectification);
  EXPECT_NEAR(o.baseline, 0.12, 1e-12);
}

TEST(StereoCalibration, BadFilesGetOneErrorNamingTheFileAndField) {
  const fs::path d = tempDir("badcalib");
  writeText(d / "calib.txt", "cam0=[3979.911 0 1244.772; 0 3979.911]\nbaseline=193\n");
  std::string msg = errorOf([&] { readStereoCalibration((d / "calib.txt").string()); });
  EXPECT_NE(msg.find("calib.txt"), std::string::npos);
  EXPECT_NE(msg.find("cam0"), std::string::npos) << msg;
  {
    cv::FileStorage fsw((d / "rig.yaml").string(), cv::FileStorage::WRITE);
    fsw << "K1" << cv::Mat::eye(3, 3, CV_64F);
  }
  msg = errorOf([&] { readStereoCalibration((d / "rig.yaml").string()); });
  EXPECT_NE(msg.find("rig.yaml"), std::string::npos);
  EXPECT_NE(msg.find("D1"), std::string::npos) << msg;
  writeText(d / "junk.yaml", "{{{ not yaml");
  EXPECT_NE(errorOf([&] { readStereoCalibration((d / "junk.yaml").string()); }).find("junk.yaml"), std::string::npos);
  EXPECT_NE(errorOf([&] { readStereoCalibration((d / "none.txt").string()); }).find("none.txt"), std::string::npos);
}

TEST(StereoRectification, APairWithARotatedRightCameraComesOutRowAligned) {
  // Right camera rotated by 2 deg about y and 1.5 deg about x (and 1 deg
  // about z) from a rectified rig with a 0.2 m baseline.
  const cv::Matx33d K(600, 0, 320, 0, 600, 240, 0, 0, 1);
  cv::Matx33d Rc;
  cv::Rodrigues(cv::Vec3d(1.5, 2.0, 1.0) * (CV_PI / 180), Rc);
  const cv::Vec3d T = Rc * cv::Vec3d(-0.2, 0, 0);
  StereoCalibration c;
  c.K1 = cv::Mat(K), c.K2 = cv::Mat(K), c.D1 = cv::Mat::zeros(1, 5, CV_64F), c.D2 = c.D1.clone();
  c.R = cv::Mat(Rc), c.T = cv::Mat(T);
  c.needsRectification = true;
  const cv::Size size(640, 480);
  const Rectification r = rectificationFor(c, size);
  EXPECT_NEAR(r.baseline, 0.2, 1e-6);

  // Points 3-8 m away seen by both cameras.
  std::vector<cv::Point3d> world{{-0.5, -0.4, 3}, {0.3, 0.2, 4}, {0.8, -0.6, 5}, {-1.0, 0.9, 6}, {0.1, 0.1, 8}};
  std::vector<cv::Point2d> left, right;
  cv::projectPoints(world, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), left);
  cv::Vec3d rvec;
  cv::Rodrigues(Rc, rvec);
  cv::projectPoints(world, rvec, T, K, cv::noArray(), right);
  double before = 0;
  for (std::size_t i = 0; i < world.size(); ++i) before = std::max(before, std::abs(left[i].y - right[i].y));
  EXPECT_GT(before, 5);  // unrectified: rows differ by pixels
  std::vector<cv::Point2d> l2, r2;
  cv::undistortPoints(left, l2, c.K1, c.D1, r.R1, r.P1);
  cv::undistortPoints(right, r2, c.K2, c.D2, r.R2, r.P2);
  for (std::size_t i = 0; i < world.size(); ++i) {
    EXPECT_NEAR(l2[i].y, r2[i].y, 0.05) << i;
    // Disparity = f B / Z in the rectified rig.
    EXPECT_NEAR(l2[i].x - r2[i].x, r.focal * 0.2 / world[i].z, 0.05 * r.focal * 0.2 / world[i].z) << i;
  }
  // The maps move image content the same way: a dot at right[0] lands at r2[0].
  cv::Mat dotL = cv::Mat::zeros(size, CV_8UC3), dotR = dotL.clone(), outL, outR;
  cv::circle(dotR, cv::Point(cvRound(right[0].x), cvRound(right[0].y)), 3, cv::Scalar::all(255), cv::FILLED);
  rectifyPair(r, dotL, dotR, outL, outR);
  cv::Mat grey;
  cv::cvtColor(outR, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments mo = cv::moments(grey, false);
  ASSERT_GT(mo.m00, 0);
  EXPECT_NEAR(mo.m10 / mo.m00, r2[0].x + (cvRound(right[0].x) - right[0].x), 1.0);
  EXPECT_NEAR(mo.m01 / mo.m00, r2[0].y + (cvRound(right[0].y) - right[0].y), 1.0);
}

TEST(StereoPoints, DisparityBecomesBodyFramePointsAtFocalTimesBaselineOverDisparity) {
  StereoCalibration c;
  c.focal = 500, c.cx = 32, c.cy = 24, c.baseline = 0.1;
  cv::Mat d(48, 64, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  d.at<float>(24, 32) = 25;  // straight ahead, Z = 500 * 0.1 / 25 = 2 m
  d.at<float>(4, 52) = 10;   // right of and above the centre, Z = 5 m
  const PointCloud cloud = disparityToCloud(d, cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), c);
  ASSERT_EQ(cloud.size(), 48u * 64u);
  EXPECT_EQ(cloud.countFinite(), 2u);
  const Eigen::Vector3f a = cloud.points[24 * 64 + 32], b = cloud.points[4 * 64 + 52];
  EXPECT_NEAR(a.x(), 2, 1e-6);  // forward
  EXPECT_NEAR(a.y(), 0, 1e-6);
  EXPECT_NEAR(b.x(), 5, 1e-5);
  EXPECT_NEAR(b.y(), -(52 - 32) * 5.0 / 500, 1e-5);  // right of centre: negative y (left is +y)
  EXPECT_NEAR(b.z(), (24 - 4) * 5.0 / 500, 1e-5);    // above centre: positive z
  EXPECT_EQ(cloud.rgb[24 * 64 + 32], 0x1E140Au);
}
