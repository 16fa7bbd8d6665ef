#pragma once
// The stereo pipeline's part of the ground-truth sidecar (annotation/
// frame_truth.h): "stereo": {"left_mask": "scene.left-mask.png",
// "right_mask": ..., "left_disparity": 35, "right_disparity": 35}. The masks
// are 8-bit PNGs (255 = trunk) beside the sidecar, named relative to it.
#include <nlohmann/json.hpp>
#include <string>

#include "annotation/frame_truth.h"

namespace orchard {
class JsonFields;
}

namespace orchard::stereo {

void readStereoTruth(const JsonFields& root, FrameTruth& truth);  // loads the PNGs; IoError naming a bad one
void writeStereoTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin);
// Writes the masks' PNGs beside `sidecarPath` (atomically).
void saveStereoMasks(const FrameTruth& truth, const std::string& sidecarPath);
// The default mask file names of a sidecar: "x.truth.json" -> "x.left-mask.png".
std::string defaultMaskFile(const std::string& sidecarPath, bool left);

}  // namespace orchard::stereo
