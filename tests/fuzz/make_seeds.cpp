// Writes the seed corpora of tests/fuzz/corpus/<target>/ with OrchardLab's own
// writers (plus a few hand-written forms the writers do not produce):
//   build-fuzz/tests/fuzz/orchard_fuzz_seeds tests/fuzz/corpus
// Every seed is a small valid file (< 8 KB). Rerun after a format change.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotation/dataset.h"
#include "annotation/frame_truth.h"
#include "annotation/session.h"
#include "framework/params.h"
#include "io/cloud_io.h"
#include "registry/pipelines.h"

namespace fs = std::filesystem;
using namespace orchard;

namespace {
fs::path out;

std::string seed(const std::string& target, const std::string& name) {
  fs::create_directories(out / target);
  return (out / target / name).string();
}
void text(const std::string& target, const std::string& name, const std::string& content) {
  std::ofstream(seed(target, name), std::ios::binary) << content;
}

PointCloud smallCloud(bool color, bool intensity, std::uint32_t w = 4, std::uint32_t h = 3) {
  PointCloud c;
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) {
      const float z = 1.0f + 0.1f * static_cast<float>(u + v);
      c.points.emplace_back(0.25f * u, -0.5f * v, z);
      if (color) c.rgb.push_back(0x102030u * (u + 1) + v);
      if (intensity) c.intensity.push_back(10.0f * u + v);
    }
  c.width = w, c.height = h;
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: orchard_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  out = argv[1];

  // Clouds: every encoding, with and without colour / intensity, organized or not.
  PointCloud organized = smallCloud(true, false), plain = smallCloud(false, true, 5, 1);
  PointCloud withNan = smallCloud(true, true);
  withNan.points[3] = Eigen::Vector3f(NAN, NAN, NAN);
  for (const char* enc : {"ascii", "binary", "binary_compressed"}) {
    savePcd(organized, seed("cloud_pcd", std::string("organized_rgb_") + enc + ".pcd"), enc);
    savePcd(plain, seed("cloud_pcd", std::string("plain_intensity_") + enc + ".pcd"), enc);
  }
  savePcd(withNan, seed("cloud_pcd", "nan_rgb_intensity_binary.pcd"), "binary");
  savePly(organized, seed("cloud_ply", "rgb_binary.ply"), true);
  savePly(organized, seed("cloud_ply", "rgb_ascii.ply"), false);
  savePly(plain, seed("cloud_ply", "intensity_ascii.ply"), false);
  text("cloud_ply", "xyz_big_endian.ply",
       std::string("ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n") +
           std::string("\x3f\x80\x00\x00\x40\x00\x00\x00\x40\x40\x00\x00", 12));
  writeTextCloud(organized, seed("cloud_text", "rgb_space.xyz"), ' ');
  writeTextCloud(plain, seed("cloud_text", "intensity_comma.csv"), ',');
  writeTextCloud(withNan, seed("cloud_text", "nan_tab.txt"), '\t');
  text("cloud_text", "header_semicolon.csv", "x;y;z;red;green;blue\n1;2;3;255;0;0\n4;5;6;0;255;0\n");
  text("cloud_text", "header_named.txt", "# X Y Z Intensity\n0.5 1.5 2.5 7\n-1 -2 -3 9\n");
  writeLas(plain, seed("cloud_las", "format0.las"));
  writeLas(organized, seed("cloud_las", "format2_rgb.las"));
  writeLas(smallCloud(false, false, 2, 1), seed("cloud_las", "format0_coarse.las"), 0.01);

  // RGB-D: depth images (16-bit, 8-bit widened, wrong size) for an 8x6 frame.
  cv::Mat depth(6, 8, CV_16U);
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 8; ++u) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(u == v ? 0 : 900 + 10 * u + v);
  cv::imwrite(seed("rgbd_frame", "depth_u16.png"), depth);
  cv::Mat depth8;
  depth.convertTo(depth8, CV_8U, 0.1);
  cv::imwrite(seed("rgbd_frame", "depth_u8.png"), depth8);
  cv::imwrite(seed("rgbd_frame", "depth_u16_4x3.png"), depth(cv::Rect(0, 0, 4, 3)));
  cv::imwrite(seed("rgbd_frame", "colour_8x6.png"), cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 200, 30)));

  // Intrinsics in the three forms.
  text("intrinsics_json", "full.json",
       R"({"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480, "depth_unit_m": 0.001})" "\n");
  text("intrinsics_json", "no_depth_unit.json", R"({"fx": 6, "fy": 6.5, "cx": 4, "cy": 3, "width": 8, "height": 6})" "\n");
  {
    cv::Mat K = (cv::Mat_<double>(3, 3) << 600, 0, 320, 0, 601, 240, 0, 0, 1);
    cv::FileStorage y(seed("intrinsics_yaml", "camera_matrix.yaml"), cv::FileStorage::WRITE);
    y << "camera_matrix" << K << "image_width" << 640 << "image_height" << 480 << "depth_unit_m" << 0.001;
    y.release();
    cv::FileStorage y2(seed("intrinsics_yaml", "K_depth_scale.yaml"), cv::FileStorage::WRITE);
    y2 << "K" << K << "image_width" << 640 << "image_height" << 480 << "depth_scale" << 0.0002;
    y2.release();
    cv::FileStorage x(seed("intrinsics_xml", "opencv_storage.xml"), cv::FileStorage::WRITE);
    x << "camera_matrix" << K << "image_width" << 640 << "image_height" << 480;
    x.release();
  }
  text("intrinsics_xml", "pcl_grabber.xml",
       "<?xml version=\"1.0\"?>\n<intrinsics>\n  <rgb>\n    <focal_length_x>525</focal_length_x>\n"
       "    <focal_length_y>525</focal_length_y>\n    <principal_point_x>319.5</principal_point_x>\n"
       "    <principal_point_y>239.5</principal_point_y>\n  </rgb>\n  <depth>\n"
       "    <z_multiplication_factor>0.001</z_multiplication_factor>\n  </depth>\n</intrinsics>\n");

  // Stereo calibrations: stereoCalibrate's and stereoRectify's YAML, KITTI, Middlebury.
  {
    cv::Mat K = (cv::Mat_<double>(3, 3) << 700, 0, 320, 0, 700, 240, 0, 0, 1);
    cv::Mat D = cv::Mat::zeros(1, 5, CV_64F), R = cv::Mat::eye(3, 3, CV_64F);
    cv::Mat T = (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
    cv::FileStorage a(seed("stereo_calib_yaml", "stereo_calibrate.yaml"), cv::FileStorage::WRITE);
    a << "K1" << K << "D1" << D << "K2" << K << "D2" << D << "R" << R << "T" << T;
    a.release();
    cv::Mat P1 = (cv::Mat_<double>(3, 4) << 700, 0, 320, 0, 0, 700, 240, 0, 0, 0, 1, 0);
    cv::Mat P2 = (cv::Mat_<double>(3, 4) << 700, 0, 320, -84, 0, 700, 240, 0, 0, 0, 1, 0);
    cv::FileStorage b(seed("stereo_calib_yaml", "stereo_rectify_mm.yaml"), cv::FileStorage::WRITE);
    b << "units" << "mm" << "P1" << P1 << "P2" << P2;
    b.release();
    cv::FileStorage c(seed("stereo_calib_yaml", "stereo_rectify.xml.yaml"), cv::FileStorage::WRITE);
    c << "P1" << P1 << "P2" << P2 << "Q" << cv::Mat::eye(4, 4, CV_64F);
    c.release();
  }
  const std::string p = "7.215377e+02 0.000000e+00 6.095593e+02 ";
  text("stereo_calib_txt", "kitti2012.txt",
       "P0: " + p + "0.0 0.0 7.215377e+02 1.728540e+02 0.0 0.0 0.0 1.0 0.0\n"
       "P1: " + p + "-3.875744e+02 0.0 7.215377e+02 1.728540e+02 0.0 0.0 0.0 1.0 0.0\n"
       "P2: " + p + "4.485728e+01 0.0 7.215377e+02 1.728540e+02 2.163791e-01 0.0 0.0 1.0 2.745884e-03\n"
       "P3: " + p + "-3.395242e+02 0.0 7.215377e+02 1.728540e+02 2.199936e+00 0.0 0.0 1.0 2.729905e-03\n");
  text("stereo_calib_txt", "kitti2015.txt",
       "P_rect_00: " + p + "0 0 721.5 172.8 0 0 0 1 0\nP_rect_01: " + p + "-387.5 0 721.5 172.8 0 0 0 1 0\n"
       "P_rect_02: " + p + "44.8 0 721.5 172.8 0.2 0 0 1 0.003\nP_rect_03: " + p + "-339.5 0 721.5 172.8 2.2 0 0 1 0.003\n");
  text("stereo_calib_txt", "middlebury.txt",
       "cam0=[3979.911 0 1244.772; 0 3979.911 1019.507; 0 0 1]\n"
       "cam1=[3979.911 0 1369.115; 0 3979.911 1019.507; 0 0 1]\ndoffs=124.343\nbaseline=193.001\n"
       "width=2964\nheight=1988\nndisp=270\nvmin=23\nvmax=245\n");

  // Ground truth: trunks, apples, rejected detections, a convex mark; schema 1.
  {
    FrameTruth t;
    t.frame = "scene.pcd", t.source = "orchard_fuzz_seeds";
    t.trunks = {{2.0, 1.5, 0.12, true}, {4.5, -1.0, 0.2, false}};
    t.rejected = {{"trunk", Eigen::Vector3d(3, 0.5, 0)}};
    saveFrameTruth(t, seed("frame_truth", "trunks.truth.json"));
    FrameTruth a;
    a.frame = "tree_C.png", a.source = "orchard_fuzz_seeds", a.exhaustive = false;
    AppleTruth apple;
    apple.id = "apple-1", apple.kind = "red", apple.centre = {0.1, -0.2, 1.4}, apple.diameter = 0.075;
    apple.visibility = AppleVisibility::Partial, apple.box = ImageBox{10, 12, 40, 44};
    a.apples = {apple};
    a.rejected = {{"apple", Eigen::Vector3d(0.2, 0.1, 1.5)}};
    saveFrameTruth(a, seed("frame_truth", "apples.truth.json"));
    FrameTruth c;
    c.frame = "fruit_depth.png";
    c.convexFruit = {{ImageBox{1, 2, 30, 40}, "apple", 2}, {ImageBox{5, 5, 9, 9}, "plum", 0}};
    saveFrameTruth(c, seed("frame_truth", "convex.truth.json"));
  }
  text("frame_truth", "schema1.truth.json",
       R"({"schema_version": 1, "frame": "ground", "trunks": [{"x": 1.0, "y": 2.0, "diameter": 0.1}]})" "\n");
  text("frame_truth", "stereo.truth.json",
       R"({"schema_version": 2, "kind": "orchardlab-frame-truth", "frame": "i3_ref.png", "stereo": )"
       R"({"left_disparity": 31.5, "right_disparity": 30.0}})" "\n");

  // Datasets, sessions and presets of every pipeline.
  for (const PipelineInterface* pipe : pipelines()) {
    const std::string id = pipe->id();
    Dataset d;
    d.pipeline = id;
    d.frames = {{(out / "row1" / "a.pcd").string(), (out / "row1" / "a.truth.json").string()},
                {(out / "b.png").string(), (out / "b.truth.json").string()}};
    saveDataset(d, seed("dataset", id + ".json"));
    Session s;
    s.pipeline = id;
    s.dataset = (out / "orchardlab-dataset.json").string();
    s.frames = {(out / "a.pcd").string(), (out / "sub" / "b.pcd").string()};
    s.current = 1;
    s.params = pipe->defaultParams().toJson(id);
    s.view = {{"zoom", 1.5}, {"layers", {"cloud", "detections"}}};
    saveSession(s, seed("session", id + ".orchardlab"));
    pipe->defaultParams().savePreset(seed("preset", id + ".json"), id);
  }
  text("preset", "partial.json", R"({"pipeline": "trunks", "params": {"t_o": 150, "max_range": 15}})" "\n");

  // The convex pipeline's label objects.
  text("convex_objects", "objects.json",
       R"([{"id": 1, "kind": "fruit", "shape": "apple"}, {"id": 2, "kind": "leaf"}])" "\n");
  text("convex_objects", "empty.json", "[]\n");
  std::cout << "seeds written to " << out << "\n";
  return 0;
}
