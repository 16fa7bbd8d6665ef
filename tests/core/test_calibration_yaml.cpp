// OrchardLab's own reader of calibration YAML (framework/calibration_tree),
// which replaced cv::FileStorage for YAML: whatever OpenCV writes it must read
// as OpenCV reads it back (the oracle is OpenCV itself), ROS camera_info files
// too, and anything else is one IoError naming the file and line, at once.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "framework/calibration_tree.h"
#include "framework/errors.h"
#include "rgbd/rgbd_io.h"
#include "stereo/stereo_calibration.h"
#include "test_temp.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

fs::path scratch() { return orchard::testing::scratchDir("orchard_calib_yaml"); }

std::string writeText(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// Every value kind a calibration holds, as cv::FileStorage writes it.
struct Written {
  cv::Mat k64, d32, mask8, rgb64, row30;
  int width = 1280;
  double tiny = 1.25e-300, negative = -0.125, third = 1.0 / 3.0;
  std::string name = "left camera: ZED #2";
  std::vector<int> ids{3, -1, 40000};
};

Written sample() {
  Written w;
  w.k64 = (cv::Mat_<double>(3, 3) << 700.5, 0, 640.25, 0, 701.125, 360.75, 0, 0, 1);
  w.d32 = (cv::Mat_<float>(1, 5) << -0.17f, 0.025f, 1e-4f, -2e-5f, 0);
  w.mask8 = (cv::Mat_<uchar>(2, 2) << 0, 255, 7, 128);
  w.rgb64 = cv::Mat(2, 2, CV_64FC3);
  for (int i = 0; i < 12; ++i) w.rgb64.ptr<double>()[i] = i * 0.1 - 0.35;
  w.row30 = cv::Mat(1, 30, CV_64F);
  for (int i = 0; i < 30; ++i) w.row30.at<double>(i) = std::pow(-1.7, i);  // wraps over several lines
  return w;
}

std::string writeWithOpenCv(const Written& w, const std::string& file) {
  const std::string path = (scratch() / file).string();
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  fs << "K" << w.k64 << "D" << w.d32 << "mask" << w.mask8 << "rgb" << w.rgb64 << "row" << w.row30;
  fs << "image_width" << w.width << "tiny" << w.tiny << "negative" << w.negative << "third" << w.third;
  fs << "name" << w.name << "ids" << w.ids;
  fs << "rig" << "{" << "baseline" << 0.12 << "units" << "m" << "}";
  return path;
}

void expectSameMatrix(const cv::Mat& ours, const cv::Mat& theirs, const std::string& what) {
  ASSERT_EQ(ours.rows, theirs.rows) << what;
  ASSERT_EQ(ours.cols, theirs.cols) << what;
  ASSERT_EQ(ours.channels(), theirs.channels()) << what;
  cv::Mat t;
  theirs.convertTo(t, CV_64FC(theirs.channels()));
  for (std::size_t i = 0; i < t.total() * t.channels(); ++i)
    EXPECT_EQ(ours.ptr<double>()[i], t.ptr<double>()[i]) << what << " element " << i;
}

std::string errorOf(const std::string& text) {
  const std::string path = writeText("bad.yaml", text);
  try {
    readCalibrationFile(path, "calibration");
  } catch (const IoError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(CalibrationYaml, ReadsWhatOpenCvWritesExactlyAsOpenCvReadsItBack) {
  const Written w = sample();
  for (const char* file : {"written.yaml", "written.xml", "written.json"}) {
    SCOPED_TRACE(file);
    const std::string path = writeWithOpenCv(w, file);
    cv::FileStorage theirs(path, cv::FileStorage::READ);
    ASSERT_TRUE(theirs.isOpened());
    const CalibNode ours = readCalibrationFile(path, "calibration");
    for (const char* key : {"K", "D", "mask", "rgb", "row"}) {
      cv::Mat m;
      theirs[key] >> m;
      expectSameMatrix(calibMatrix(ours, key, path), m, key);
    }
    EXPECT_EQ(calibInt(ours, "image_width", 0, 100000, path), static_cast<int>(theirs["image_width"]));
    for (const char* key : {"tiny", "negative", "third"})
      EXPECT_EQ(calibNumber(ours, key, path).value(), theirs[key].real()) << key;
    EXPECT_EQ(calibString(ours, "name").value(), theirs["name"].string());
    const CalibNode* ids = ours.find("ids");
    ASSERT_TRUE(ids && ids->kind == CalibNode::Kind::Seq);
    ASSERT_EQ(ids->items.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(ids->items[i].number().value(), w.ids[i]);
    const CalibNode* rig = ours.find("rig");
    ASSERT_TRUE(rig);
    EXPECT_EQ(calibNumber(*rig, "baseline", path).value(), 0.12);
    EXPECT_EQ(calibString(*rig, "units").value(), "m");
  }
}

// A camera_info file as ROS's camera_calibration writes it: no %YAML
// directive, matrices without dt, a quoted-free camera name.
TEST(CalibrationYaml, ReadsARosCameraInfoFile) {
  const std::string path = writeText("ros.intrinsics.yaml",
                                     "image_width: 640\n"
                                     "image_height: 480\n"
                                     "camera_name: narrow_stereo/left\n"
                                     "camera_matrix:\n"
                                     "  rows: 3\n"
                                     "  cols: 3\n"
                                     "  data: [525.5, 0, 319.5, 0, 526.25, 239.5, 0, 0, 1]\n"
                                     "distortion_model: plumb_bob\n"
                                     "distortion_coefficients:\n"
                                     "  rows: 1\n"
                                     "  cols: 5\n"
                                     "  data: [0.1, -0.2, 0, 0, 0]\n"
                                     "rectification_matrix:\n"
                                     "  rows: 3\n"
                                     "  cols: 3\n"
                                     "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  const CameraIntrinsics k = loadIntrinsics(path);
  EXPECT_EQ(k.fx, 525.5);
  EXPECT_EQ(k.fy, 526.25);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.cy, 239.5);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
}

// The same map written in the forms YAML allows: block and flow, a sequence
// at its key's column, maps inside sequence items, quoted keys, comments.
TEST(CalibrationYaml, BlockAndFlowFormsOfOneMapAgree) {
  const std::string block = writeText("block.yaml",
                                      "%YAML:1.0\n---\n# a rig\n"
                                      "m: !!opencv-matrix\n   rows: 1\n   cols: 3\n   dt: d\n"
                                      "   data:\n     - 1.5\n     - -2.\n     - 3e2\n"
                                      "cams:\n- id: 1   # left\n  name: 'L #1'\n- id: 2\n  name: R\n"
                                      "\"quoted key\": 4\n...\nignored: after the end\n");
  const std::string flow = writeText("flow.yaml",
                                     "m: {rows: 1, cols: 3, dt: d, data: [1.5,\n    -2., 3e2]}\n"
                                     "cams: [ {id: 1, name: 'L #1'}, { id: 2, name: R } ]\n"
                                     "quoted key: 4\n");
  for (const std::string& path : {block, flow}) {
    SCOPED_TRACE(path);
    const CalibNode root = readCalibrationFile(path, "calibration");
    const cv::Mat m = calibMatrix(root, "m", path);
    ASSERT_EQ(m.total(), 3u);
    EXPECT_EQ(m.at<double>(0), 1.5);
    EXPECT_EQ(m.at<double>(1), -2.0);
    EXPECT_EQ(m.at<double>(2), 300.0);
    const CalibNode* cams = root.find("cams");
    ASSERT_TRUE(cams && cams->items.size() == 2u);
    EXPECT_EQ(calibString(cams->items[0], "name").value(), "L #1");
    EXPECT_EQ(calibInt(cams->items[1], "id", 0, 9, path), 2);
    EXPECT_EQ(calibInt(root, "quoted key", 0, 9, path), 4);
    EXPECT_EQ(root.find("ignored"), nullptr);
  }
}

TEST(CalibrationYaml, NumbersAreDecimalOnly) {
  const std::string path = writeText("numbers.yaml",
                                     "hex: 0x10\nunderscore: 1_000\nquoted: \"5\"\ninf: .Inf\nminus_inf: -.inf\n"
                                     "nan: .NaN\nbig: 1e300\ntrailing_dot: 7.\nplus: +.5\n");
  const CalibNode root = readCalibrationFile(path, "calibration");
  for (const char* text : {"hex", "underscore", "quoted"}) EXPECT_FALSE(root.find(text)->number()) << text;
  EXPECT_EQ(root.find("inf")->number().value(), HUGE_VAL);
  EXPECT_EQ(root.find("minus_inf")->number().value(), -HUGE_VAL);
  EXPECT_TRUE(std::isnan(root.find("nan")->number().value()));
  EXPECT_EQ(root.find("big")->number().value(), 1e300);
  EXPECT_EQ(root.find("trailing_dot")->number().value(), 7.0);
  EXPECT_EQ(root.find("plus")->number().value(), 0.5);
  EXPECT_THROW(calibInt(root, "big", 0, 100, path), IoError);
  EXPECT_THROW(calibNumber(root, "hex", path), IoError);
}

// Each is one IoError naming the file and the line, never a hang: what
// OpenCV's parser looped on included.
TEST(CalibrationYaml, MalformedFilesAreOneErrorNamingTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a: 1\n\tb: 2\n", "line 2: a tab in the indentation"},
      {"a: [1, 2,\n  3\nb: 4\n", "line 1: the [ opened here is never closed"},
      {"a: 1\nb: 2\na: 3\n", "line 3: key \"a\" appears twice (first on line 1)"},
      {"a: &x 1\nb: *x\n", "line 1: anchors and aliases"},
      {"a: |\n  text\n", "line 1: block scalars"},
      {"---\na: 1\n---\nb: 2\n", "line 3: a second document"},
      {"a:\n    b: 1\n  c: 2\n", "line 3: unexpected indentation"},
      {"a: b: c\n", "line 1: a second 'key:' on one line"},
      {"a: \"open\n", "line 1: a quoted value must end on its line"},
      {"a: 1\njust text\n", "line 2: expected 'key: value'"},
      {"- 1\n- 2\n", "the top level is no map"},
      {"a: [1 2] 3\n", "line 1: unexpected '3'"},
      {"a: {b 1}\n", "line 1: expected ':' after the key"},
      {"%YAML:1.ws: 3\n   cols: 3\n   dt: d\n  1.0-\n", "line 2: the top level must start at the first column"},
      {"%YAML:1.0\n   cols: 3\n  1.0-\n", "line 2: the top level must start at the first column"},
      {std::string(100000, '[') + std::string(100000, ']'), "nested deeper than 64 levels"},
      {"", "no keys"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string what = errorOf(text);
    EXPECT_NE(what.find(expected), std::string::npos) << "for:\n" << text.substr(0, 60) << "\ngot: " << what;
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
  }
  // Deep block nesting by indentation is bounded too.
  std::string deep;
  for (int i = 0; i < 200; ++i) deep += std::string(i, ' ') + "k:\n";
  EXPECT_NE(errorOf(deep).find("nested deeper than 64 levels"), std::string::npos);
}

// The matrix checks that kept cv::FileStorage from allocating by declaration.
TEST(CalibrationYaml, AMatrixMustHoldWhatItDeclares) {
  const auto matrixError = [](const std::string& body) {
    const std::string path = writeText("m.yaml", "m: !!opencv-matrix\n" + body);
    try {
      calibMatrix(readCalibrationFile(path, "calibration"), "m", path);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(matrixError("   rows: 10000\n   cols: 10000\n   dt: d\n   data: [ 1. ]\n").find("declares 10000x10000 but holds 1"),
            std::string::npos);
  EXPECT_NE(matrixError("   rows: 3.5\n   cols: 1\n   data: [ 1. ]\n").find("m.rows must be a whole number"),
            std::string::npos);
  EXPECT_NE(matrixError("   rows: 1\n   cols: 1\n   dt: q\n   data: [ 1. ]\n").find("m.dt must name"), std::string::npos);
  EXPECT_NE(matrixError("   rows: 1\n   cols: 2\n   data: [ 1., one ]\n").find("item 2 is not a number"),
            std::string::npos);
  EXPECT_EQ(matrixError("   rows: 1\n   cols: 2\n   dt: 2f\n   data: [ 1., 2., 3., 4. ]\n"), "(accepted)");
}

// Megabytes of a valid calibration read in well under a second: the parser is
// linear (a wrapped data list is joined once, not per line).
TEST(CalibrationYaml, ALargeMatrixIsReadWhole) {
  std::string text = "%YAML:1.0\n---\nm: !!opencv-matrix\n   rows: 500\n   cols: 500\n   dt: f\n   data: [";
  for (int i = 0; i < 250000; ++i) text += std::string(i == 0 ? "" : i % 8 == 0 ? ",\n       " : ",") + " 1.5";
  text += " ]\n";
  const std::string path = writeText("large.yaml", text);
  const cv::Mat m = calibMatrix(readCalibrationFile(path, "calibration"), "m", path);
  EXPECT_EQ(m.total(), 250000u);
  EXPECT_EQ(cv::sum(m)[0], 375000.0);
}

// Every seed of the two YAML fuzz targets is a valid calibration for its reader.
TEST(CalibrationYaml, TheFuzzSeedsAreValidCalibrations) {
  const fs::path corpus = fs::path(ORCHARD_SOURCE_DIR) / "tests/fuzz/corpus";
  for (const auto& e : fs::directory_iterator(corpus / "intrinsics_yaml")) {
    const fs::path copy = scratch() / "seed.intrinsics.yaml";
    fs::copy_file(e.path(), copy, fs::copy_options::overwrite_existing);
    EXPECT_NO_THROW(loadIntrinsics(copy.string())) << e.path();
  }
  for (const auto& e : fs::directory_iterator(corpus / "stereo_calib_yaml")) {
    const fs::path copy = scratch() / "seed_rig.yaml";
    fs::copy_file(e.path(), copy, fs::copy_options::overwrite_existing);
    EXPECT_NO_THROW(stereo::readStereoCalibration(copy.string())) << e.path();
  }
}

// A file too large to be a calibration is refused by its size, before it is
// read (a sparse 65 MB file: no disk is used).
TEST(CalibrationYaml, AFileOver64MbIsRefusedBeforeItIsRead) {
  const std::string path = writeText("huge.yaml", "a: 1\n");
  fs::resize_file(path, 65u << 20);
  try {
    readCalibrationFile(path, "calibration");
    FAIL() << "a 65 MB file was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("over 64 MB"), std::string::npos) << e.what();
  }
  fs::remove(path);
}
