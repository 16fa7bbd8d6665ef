#pragma once
// Ground truth for the trunk pipeline: trunk positions in the ground frame of a
// frame (origin on the ground below the sensor, x along the sensor heading,
// y left, z up) with their diameters. Stored as JSON:
//   {"schema_version": 1, "frame": "ground", "trunks": [{"x":..,"y":..,"diameter":..,
//     "visible": true}], "source": "..."}
// "visible": false marks trunks that exist but that the sensor cannot see
// (outside the field of view, beyond range, fully hidden); evaluation neither
// asks for them (no miss) nor punishes a detection of them (no false positive).
#include <string>
#include <vector>

namespace orchard {

struct TrunkTruth {
  double x = 0;
  double y = 0;
  double diameter = 0;
  bool visible = true;
};

struct TrunkGroundTruth {
  std::vector<TrunkTruth> trunks;
  std::string source;  // what produced it (generator and seed, annotator...)
};

constexpr int kTrunkTruthSchemaVersion = 1;

TrunkGroundTruth loadTrunkTruth(const std::string& path);  // throws IoError
void saveTrunkTruth(const TrunkGroundTruth& truth, const std::string& path);  // atomic

}  // namespace orchard
