#pragma once
// Raster pictures of the intermediate results, in the colours of the paper's
// Fig. 5 and 7, for `trunks run --dump-dir` and documentation. (The GUI draws
// the same layers itself, as vector items.)
#include <opencv2/core/mat.hpp>
#include <string>

#include "annotation/frame_truth.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::trunks {

// Polar image `level` (0-based): shape grey (filled holes darker), coin starts
// green, drops white, entrances purple, exploration cyan, ejected orange, stuck
// red; on I_N also candidate squares (K_O) accepted green / rejected red, and
// the 5 m and 10 m range lines; ground-truth trunks as blue circles (visible)
// or dark blue (not visible). `scale` enlarges pixels.
cv::Mat drawPolarLevel(const TrunkFrame& frame, int level, int scale = 1,
                       const FrameTruth* truth = nullptr);

// The density map M_D (log scale) with the candidate squares.
cv::Mat drawDensityMap(const TrunkFrame& frame, int kO, int scale = 1);

// `--dump-dir`'s pictures of a run: STEM_polarN.png for every level (I_N
// enlarged 8x, the others 2x) and STEM_density.png. IoError naming the file
// that cannot be written.
void writeTrunkPictures(const TrunkFrame& frame, const std::string& stem, const FrameTruth* truth, int kO);

}  // namespace orchard::trunks
