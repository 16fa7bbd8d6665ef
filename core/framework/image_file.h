#pragma once
// An image written as PNG atomically (framework/atomic_file.h): masks, label
// images and pictures, never left half-written.
#include <opencv2/core/mat.hpp>
#include <string>

namespace orchard {

// 8- or 16-bit, 1, 3 or 4 channels; throws IoError naming the file.
void writePngAtomically(const std::string& path, const cv::Mat& image);

}  // namespace orchard
