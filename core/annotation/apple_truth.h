#pragma once
// Ground truth for the apple pipeline: one entry per real fruit (or reference
// ball) of a frame, in the camera frame of that frame (OpenCV axes: x right,
// y down, z forward, metres).
//
// Sources differ in what they know: synthetic trees know everything; the GRAP
// recordings know an image box and a caliper diameter per fruit, and the centre
// only as estimated from the depth inside the box (centreKnown tells).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace orchard {

enum class AppleVisibility { Full, Partial, Unknown };

struct ImageBox {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // pixels, u0 < u1, v0 < v1
  bool contains(double u, double v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};

struct AppleTruth {
  std::string id;                  // fruit id ("2118", "BALL_060", "apple-17"), may be empty
  std::string kind;                // "red", "bicoloured", "green", "ball", or empty
  Eigen::Vector3d centre{0, 0, 0};  // m, camera frame
  bool centreKnown = true;         // false: centre is an estimate, do not score Δx/Δy/Δz on it
  double diameter = 0;             // m
  AppleVisibility visibility = AppleVisibility::Unknown;
  std::optional<ImageBox> box;     // in the colour image, when known
};

using AppleTruthList = std::vector<AppleTruth>;

}  // namespace orchard
