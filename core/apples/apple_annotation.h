#pragma once
// Annotating an apple from one click on the colour image: the reviewer points
// at the fruit, the depth under the click says how far it is, and a sphere of
// a given diameter is put behind that surface. Qt-free, so the GUI's gesture
// and any scripted annotation compute the same apple.
//
// The clicked surface depth is the median of the valid depths in a small
// window around the pixel (one pixel's depth is noisy and may be missing on a
// fruit's rim); the surface point is where the pixel's view ray reaches that
// depth, and the centre lies one radius further along the ray (the ray
// through a sphere's projected centre meets its surface one radius before its
// centre). The image box is the sphere's projected disc, clipped to the image.
#include <optional>

#include "annotation/apple_truth.h"
#include "framework/cloud.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

struct AppleAtPixelOptions {
  int window = 3;      // half-size of the depth window, pixels (7 x 7)
  int maxWindow = 12;  // widened (3 pixels at a time) up to this while it has no valid depth
};

// From the depth image of an RGB-D frame. nullopt when (u, v) or the diameter
// is not usable (non-finite, outside the image, diameter <= 0) or there is no
// valid depth near the click. The apple has centreKnown = true, visibility
// Unknown, empty id and kind.
std::optional<AppleTruth> appleAtPixel(const RgbdFrame& frame, double u, double v, double diameter,
                                       const AppleAtPixelOptions& options = {});

// From an organized camera-frame cloud (pixel (u, v) is point v * width + u)
// and its intrinsics; the depth is each point's z.
std::optional<AppleTruth> appleAtPixel(const PointCloud& organized, const CameraIntrinsics& intrinsics, double u,
                                       double v, double diameter, const AppleAtPixelOptions& options = {});

// The sphere's projected disc as an image box (clipped to the image when the
// intrinsics have a size); nullopt for a centre not in front of the camera.
std::optional<ImageBox> projectedDiscBox(const Eigen::Vector3d& centre, double diameter,
                                         const CameraIntrinsics& intrinsics);

}  // namespace orchard::apples
