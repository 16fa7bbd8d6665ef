#pragma once
// Disparity maps on disk. Every reader returns CV_32F in pixels, NaN where
// the file gives none; IoError naming the file on failure.
//  * PFM (Middlebury 2014 and later): float, bottom row first, scale < 0 =
//    little endian; infinity = none.
//  * 16-bit PNG (KITTI): value / 256, 0 = none.
//  * 8-bit PNG: value / scale (ISCC 2019: scale 1; Middlebury 2003: scale 4),
//    0 = none.
//  * float TIFF: pixels, 0 = none (Pandora's cones right view).
#include <opencv2/core.hpp>
#include <string>

namespace orchard {

// scale8: the divisor of an 8-bit map (the caller knows the dataset).
cv::Mat readDisparity(const std::string& path, double scale8 = 1.0);
cv::Mat readPfm(const std::string& path);
// Writes by extension: .pfm (pixels, NaN as infinity), .png (16-bit, value *
// 256 rounded, 0 = none, as KITTI writes it). Atomic: temporary + rename.
void writeDisparity(const cv::Mat& disparity, const std::string& path);

}  // namespace orchard
