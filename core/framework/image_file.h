#pragma once
// Image files in and out. Reading checks the file first (a FIFO would block
// OpenCV forever; a directory or device gives a useless "cannot decode");
// writing is PNG, atomic (framework/atomic_file.h): masks, label images and
// pictures, never left half-written.
#include <opencv2/core/mat.hpp>
#include <string>

namespace orchard {

// cv::imread after requireRegularFile (framework/input_limits.h), which
// throws IoError naming the file. A file OpenCV cannot decode gives an empty
// Mat, so each caller keeps its own message ("cannot decode depth image").
// Only PNG, JPEG, TIFF, BMP and PNM content reaches OpenCV (by the first
// bytes: its other decoders -- DICOM, JPEG 2000, ... -- are not ours to trust).
// Decoded images are limited to the reader memory budget as well (OpenCV's
// own pixel limit, OPENCV_IO_MAX_IMAGE_PIXELS, is lowered to it when unset).
cv::Mat readImageFile(const std::string& path, int flags);

// 8- or 16-bit, 1, 3 or 4 channels; throws IoError naming the file.
void writePngAtomically(const std::string& path, const cv::Mat& image);

}  // namespace orchard
