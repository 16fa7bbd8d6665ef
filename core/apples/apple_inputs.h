#pragma once
// Loading one apple frame and its ground truth from files, by the rules the CLI
// documents (and the GUI will share):
//   FRAME an image (.png .jpg .tif ...): an RGB-D frame; depth and intrinsics are
//         the given files, else found by findRgbdCompanions (rgbd/rgbd_io.h:
//         STEM_C.png -> STEM_D_depth_u16.png, STEM_depth.png|tiff; STEM.intrinsics.json,
//         intrinsics.json in the folder ...). Missing either is an error.
//   FRAME a cloud (.pcd .ply ...): an RGB-D frame with the cloud's colours when a
//         depth image and intrinsics are given or found beside it (PCL grabber:
//         STEM.pcd + STEM_depth.tiff + STEM.xml), else the coloured cloud itself.
//   truth: the given file (a FrameTruth sidecar, annotation/frame_truth.h), else the
//         sidecar STEM.truth.json beside the frame, else the GRAP annotations
//         beside it (STEM_annotations.csv + labelmap + fruit_measures*.csv; see
//         grap_truth.h), which label only some fruits (truthExhaustive = false).
#include <string>
#include <vector>

#include "apples/apple_batch.h"

namespace orchard::apples {

struct AppleInputFiles {
  std::string frame;
  std::string depth;       // empty: by the naming rule
  std::string intrinsics;  // empty: by the naming rule
  std::string truth;       // empty: sidecar, then GRAP annotations, else none
  bool findTruth = true;   // look for truth beside the frame when `truth` is empty
};

// Throws IoError / Error naming the file. `files` (may be null) collects every
// file read, for provenance.
AppleBatchInput loadAppleInput(const AppleInputFiles& in, std::vector<std::string>* files = nullptr);

}  // namespace orchard::apples
