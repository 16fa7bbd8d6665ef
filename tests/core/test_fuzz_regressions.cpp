// Inputs the fuzz targets (tests/fuzz) found, fed to the same readers in the
// normal test suite: each must be refused with an orchard::Error (or read),
// never crash or reach undefined behaviour. The bytes are the minimized
// reproducers in tests/fuzz/regressions/<target>/, which the fuzz build also
// replays (ctest -L fuzz).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotation/session.h"
#include "convex/convex_input.h"
#include "convex/fruit_scenes.h"
#include "framework/errors.h"
#include "io/bag/bag_messages.h"
#include "io/bag/cdr.h"
#include "io/cloud_io.h"
#include "rgbd/rgbd_io.h"
#include "stereo/stereo_calibration.h"
#include "test_temp.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

std::string regression(const std::string& target, const std::string& name) {
  const fs::path p = fs::path(ORCHARD_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / target / name;
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in) << p;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The reproducer under the file name the reader expects, in a fresh folder.
std::string asFile(const std::string& bytes, const std::string& name) {
  const fs::path dir = orchard::testing::scratchDir("orchard_fuzz_regr");
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

}  // namespace

// fuzz_session: "current": 1e300 with an empty frame list passed the bound
// check and was cast to int (UBSan: outside the range of int).
// A PointCloud2 of width 0 and about 4 billion rows fits any data (0 bytes a
// row): the conversion walked every empty row for minutes. It is an empty
// cloud at once.
TEST(FuzzRegressions, ABagCloudWithoutWidthIsEmptyAtOnce) {
  const std::string bytes = regression("bag_messages", "cloud-no-width-four-billion-rows-timeout.cdr");
  ASSERT_EQ(bytes[0], 0);  // the target's type byte: PointCloud2
  const std::vector<std::uint8_t> cdr(bytes.begin() + 1, bytes.end());
  bag::PointCloud2Msg m;
  bag::decodeCdr(cdr, m, "fuzz");
  EXPECT_EQ(m.width, 0u);
  EXPECT_GT(m.height, 1000000u);
  EXPECT_TRUE(bag::toCloud(m, "fuzz").empty());
}

// A depth image whose row step is an odd number of bytes: cv::Mat threw its
// own exception past ours. It is an IoError naming the message.
TEST(FuzzRegressions, ABagImageWithAnOddRowStepIsAnIoError) {
  const std::string bytes = regression("bag_messages", "depth-image-odd-row-step-cv-exception.cdr");
  ASSERT_EQ(bytes[0] % 4, 1);  // Image
  const std::vector<std::uint8_t> cdr(bytes.begin() + 1, bytes.end());
  bag::ImageMsg m;
  bag::decodeCdr(cdr, m, "fuzz image");
  EXPECT_THROW(bag::toDepthImage(m, "fuzz image"), IoError);
}

TEST(FuzzRegressions, SessionCurrentFarOutOfRangeIsRefused) {
  const std::string path =
      asFile(regression("session", "current-1e300-no-frames.orchardlab"), "work.orchardlab");
  try {
    loadSession(path);
    FAIL() << "a current frame index of 1e300 was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("current"), std::string::npos) << e.what();
  }
}

// fuzz_intrinsics_yaml: calibration YAML intrinsics (read by OpenCV FileStorage when found).
//  * image_width 1e300 was cast to int (UBSan);
//  * a malformed key made FileStorage throw std::length_error, which is no
//    cv::Exception and escaped the reader;
//  * a camera_matrix whose rows x cols exceed its data made FileStorage
//    allocate 48 GB (ASan: allocator out of memory) before reading it.
TEST(FuzzRegressions, IntrinsicsYamlBadSizesAndParserErrorsAreIoErrors) {
  for (const char* name : {"image-width-1e300.yaml", "filestorage-throws-length-error.yaml",
                           "matrix-rows-cols-beyond-data.yaml"}) {
    const std::string path = asFile(regression("intrinsics_yaml", name), "input.intrinsics.yaml");
    EXPECT_THROW(loadIntrinsics(path), IoError) << name;
  }
}

// fuzz_stereo_calib_yaml: a root that is a sequence, not a map (cv::Exception
// from FileStorage::operator[] escaped), a matrix larger than its data (the
// same 48 GB allocation), and P1/P2 given as 1x12 (at<double>(1, 2) read past
// the matrix; no sanitizer sees it inside OpenCV's allocation).
TEST(FuzzRegressions, StereoCalibrationYamlBadStructureIsIoError) {
  for (const char* name : {"root-not-a-map.yaml", "matrix-rows-cols-beyond-data.yaml", "p1-p2-1x12.yaml"}) {
    const std::string path = asFile(regression("stereo_calib_yaml", name), "rig.yaml");
    EXPECT_THROW(stereo::readStereoCalibration(path), IoError) << name;
  }
}

// fuzz_convex_objects: an object id of 1e30 was converted by get<int>()
// (UBSan: outside the range of int).
TEST(FuzzRegressions, ConvexObjectIdOutOfRangeIsIoError) {
  const std::string labels = asFile("", "scene.labels.png");
  ASSERT_TRUE(cv::imwrite(labels, cv::Mat(6, 8, CV_16U, cv::Scalar(1))));
  std::ofstream(convex::objectsPathFor(labels), std::ios::binary) << regression("convex_objects", "id-1e30.json");
  try {
    convex::loadObjectLabels(labels, cv::Size(8, 6));
    FAIL() << "an object id of 1e30 was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("id"), std::string::npos) << e.what();
  }
}

// fuzz_intrinsics_yaml, fuzz_stereo_calib_yaml: OpenCV 4.6's YAML parser
// never returned on these (a number with garbage alone on a line less
// indented than its map, keys and tags no writer makes). OrchardLab's own
// parser (framework/calibration_yaml.cpp) refuses each at once, naming the
// line; a regression here hangs until ctest's timeout. And (XML) NUL bytes
// that made OpenCV read through a null pointer.
TEST(FuzzRegressions, YamlThatHangsOpenCvsParserIsRefusedNamingTheLine) {
  for (const auto& [target, name] : std::vector<std::pair<std::string, std::string>>{
           {"intrinsics_yaml", "opencv-yaml-parser-hangs.yaml"},
           {"intrinsics_yaml", "opencv-yaml-parser-hangs-2.yaml"},
           {"intrinsics_yaml", "opencv-yaml-parser-hangs-3.yaml"},
           {"stereo_calib_yaml", "opencv-yaml-parser-hangs.yaml"},
           {"stereo_calib_yaml", "opencv-yaml-parser-hangs-2.yaml"},
           {"intrinsics_xml", "nul-bytes-in-declaration-segv.xml"}}) {
    const std::string path = asFile(regression(target, name), target == "stereo_calib_yaml" ? "rig2.yaml"
                                                              : target == "intrinsics_xml" ? "cam.intrinsics.xml"
                                                                                            : "cam.intrinsics.yaml");
    try {
      if (target == "stereo_calib_yaml") stereo::readStereoCalibration(path);
      else loadIntrinsics(path);
      FAIL() << target << "/" << name << " was accepted";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("line ") != std::string::npos || what.find("control byte") != std::string::npos)
          << target << "/" << name << ": " << what;
    }
  }
  // The minimal form, and a well-formed file with a flow sequence over lines.
  const std::string minimal = asFile("%YAML:1.0\n   cols: 3\n  1.0-\n", "minimal.intrinsics.yaml");
  EXPECT_THROW(loadIntrinsics(minimal), IoError);
  const std::string good = asFile("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                  "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                  "   data: [ 500., 0., 320.,\n       0., 500., 240., 0., 0., 1. ]\n",
                                  "good.intrinsics.yaml");
  EXPECT_NO_THROW(loadIntrinsics(good));
}

// fuzz_rgbd_frame: bytes that are no PNG, named depth.png, reached OpenCV's
// DICOM decoder (GDCM), whose assert aborted the process. Only PNG, JPEG,
// TIFF, BMP and PNM signatures reach cv::imread now.
TEST(FuzzRegressions, ImageOfAFormatWeDoNotReadNeverReachesOpenCvsOtherDecoders) {
  const std::string path = asFile(regression("rgbd_frame", "dicom-content-gdcm-assert.bin"), "frame_depth.png");
  EXPECT_THROW(readDepthImage(path), IoError);
  EXPECT_THROW(readColorImage(path), IoError);
}

// fuzz_cloud_pcd: an empty FIELDS line, later a full header: PCL's reader
// dereferenced null (SIGSEGV). A repeated header keyword is refused first.
TEST(FuzzRegressions, PcdHeaderRepeatingFieldsIsRefusedBeforePcl) {
  const std::string path = asFile(regression("cloud_pcd", "repeated-FIELDS-line-empty-first-segv.pcd"), "repeated.pcd");
  try {
    loadCloud(path);
    FAIL() << "loaded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("repeated.pcd"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("FIELDS"), std::string::npos) << e.what();
  }
}

// fuzz_cloud_pcd: a first line of one space before "# .PCD": PCL's reader
// dereferenced null (SIGSEGV). A blank header line is refused first.
TEST(FuzzRegressions, PcdHeaderWithABlankLineIsRefusedBeforePcl) {
  const std::string path = asFile(regression("cloud_pcd", "blank-first-header-line-segv.pcd"), "blank.pcd");
  try {
    loadCloud(path);
    FAIL() << "loaded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("blank.pcd"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blank line"), std::string::npos) << e.what();
  }
}
