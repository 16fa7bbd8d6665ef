#include "framework/png_file.h"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"

namespace orchard {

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
