#include "framework/image_file.h"

#include <cstdlib>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/input_limits.h"

namespace orchard {
namespace {

// OpenCV reads its pixel limit once, at the first decode, from the
// environment; a PNG header claiming 30000 x 30000 pixels would otherwise be
// allocated (2.7 GB) before the decoder finds the data missing. Up to 8 bytes
// a pixel (16-bit RGBA) must fit the budget; a user's own setting wins.
void limitDecodedPixels() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("OPENCV_IO_MAX_IMAGE_PIXELS")) return;
    const std::uint64_t pixels = std::min<std::uint64_t>(1ull << 30, readerMemoryBudget() / 8);
    ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(std::max<std::uint64_t>(pixels, 1u << 20)).c_str(), 0);
  });
}

}  // namespace

cv::Mat readImageFile(const std::string& path, int flags) {
  requireRegularFile(path);
  limitDecodedPixels();
  try {
    return cv::imread(path, flags);
  } catch (const cv::Exception&) {
    return {};  // undecodable, or over the pixel limit: the caller's message
  }
}

void writePngAtomically(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> png;
  bool encoded = false;
  try {
    encoded = !image.empty() && cv::imencode(".png", image, png);
  } catch (const cv::Exception&) {
    encoded = false;  // a depth or channel count PNG cannot hold
  }
  if (!encoded) throw IoError(path, "cannot encode the image as PNG");
  writeFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace orchard
