#include "framework/image_file.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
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

// OpenCV picks its decoder by the file's first bytes, not by its name, and
// Debian's build carries decoders OrchardLab never asks for (DICOM through
// GDCM, JPEG 2000, OpenEXR, ...): a fuzzed "depth.png" that looked like
// DICOM made GDCM assert and abort the process. Only the formats we read --
// PNG, JPEG, TIFF, BMP, PNM -- reach cv::imread.
bool hasImageSignature(const std::string& path) {
  unsigned char b[8] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(b), sizeof b);
  const auto n = in.gcount();
  const auto starts = [&](std::initializer_list<unsigned char> sig) {
    return static_cast<std::size_t>(n) >= sig.size() && std::equal(sig.begin(), sig.end(), b);
  };
  return starts({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A}) || starts({0xFF, 0xD8, 0xFF}) ||
         starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42}) || starts({'I', 'I', 43, 0}) ||
         starts({'M', 'M', 0, 43}) || starts({'B', 'M'}) || (n >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6');
}

}  // namespace

cv::Mat readImageFile(const std::string& path, int flags) {
  requireRegularFile(path);
  if (!hasImageSignature(path)) return {};  // the caller's "cannot decode ..." names the file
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
