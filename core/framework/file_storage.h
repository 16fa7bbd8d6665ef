#pragma once
// Reading OpenCV FileStorage files (YAML / XML calibrations) without trusting
// them. cv::FileStorage allocates a matrix by its declared rows x cols before
// it looks at the data (a 200-byte file can ask for 48 GB), asserts
// (cv::Exception) when the root is no map, and its parser can throw
// std::length_error; a real number cast to int is undefined beyond int's range.
// These helpers turn all of that into IoError naming the file and the key.
#include <opencv2/core.hpp>
#include <functional>
#include <string>

namespace orchard {

// Runs `read` on the opened file; any cv::Exception or non-orchard
// std::exception becomes IoError(path, what + the reason). orchard::Error
// passes through unchanged.
void readFileStorage(const std::string& path, const std::string& what,
                     const std::function<void(const cv::FileStorage&)>& read);

// The matrix under `key` ("!!opencv-matrix": rows, cols, dt, data), empty when
// the key is absent. IoError unless rows and cols are whole numbers in
// 1..10000 and the data hold exactly rows x cols x channels numbers.
cv::Mat fileStorageMat(const cv::FileStorage& fs, const std::string& key, const std::string& path);

// A whole number in [lo, hi] under `key`; IoError otherwise (missing, text,
// fractional, out of range).
int fileStorageInt(const cv::FileStorage& fs, const std::string& key, int lo, int hi, const std::string& path);

}  // namespace orchard
