// RGB-D frames: the input is the depth image (PNG bytes, decoded by OpenCV)
// read with a fixed valid colour image and intrinsics through readRgbdFrame,
// then turned into a cloud (rgbdToCloud); the same bytes as a colour image
// through readColorImage. Size and type checks are the code under test.
#include <opencv2/imgcodecs.hpp>

#include "fuzz_common.h"
#include "rgbd/rgbd_io.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string color = [] {
    const std::string p = orchard::fuzz::scratchDir() + "/frame_C.png";
    cv::Mat bgr(6, 8, CV_8UC3, cv::Scalar(20, 120, 200));
    if (!cv::imwrite(p, bgr)) std::abort();
    return p;
  }();
  static const std::string intrinsics = orchard::fuzz::writeHelper(
      "frame.intrinsics.json",
      R"({"fx": 6.0, "fy": 6.0, "cx": 4.0, "cy": 3.0, "width": 8, "height": 6, "depth_unit_m": 0.001})");
  const std::string& depth = orchard::fuzz::writeInput(data, size, "frame_D_depth_u16.png");
  orchard::fuzz::expectOnlyOrchardErrors(
      [&] { orchard::rgbdToCloud(orchard::readRgbdFrame(color, depth, intrinsics)); });
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::readColorImage(depth); });
}
