#pragma once
// The products of the apple pipeline's stages, kept in the frame so that views
// can draw each one: point index sets into the input cloud, clusters as index
// lists, Hough circles in image pixels, spheres and apples in the camera frame
// (OpenCV axes: x right, y down, z forward, metres).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace orchard::apples {

using IndexList = std::vector<std::uint32_t>;  // indices into the input cloud

// A circle found by the circular Hough transform in a multi-apple cluster.
struct HoughCircle {
  double u = 0, v = 0;  // centre, pixels of the colour image (or of the virtual view, see split)
  double radius = 0;    // pixels
  int cluster = -1;     // Euclidean cluster it was found in
  int votes = 0;        // Hough accumulator votes (OpenCV's, at the circle's centre)
  // true: (u, v, radius) are colour-image pixels. false: the frame has no
  // intrinsics and the circle lives in an orthographic x-y view at 1 mm/pixel
  // (u = x / 1 mm, v = y / 1 mm).
  bool inImage = true;
};

// A cluster presumed to hold one apple: a Euclidean cluster as it is, or one
// piece of a cluster split by the Hough transform.
struct AppleCluster {
  IndexList indices;
  int parent = -1;   // Euclidean cluster it comes from
  int circle = -1;   // index into AppleFrame::circles when it comes from a split, else -1
};

struct Sphere {
  Eigen::Vector3d centre{0, 0, 0};  // m
  double radius = 0;                // m
  int inliers = 0;                  // within the RANSAC threshold, of the final model
  int points = 0;                   // points it was fitted to
  bool valid = false;               // false: too few points or no model within the radius limits
};

// An apple's outline in the colour image (stage 7, apple_silhouette.h).
struct SilhouetteCircle {
  double u = 0, v = 0, radius = 0;  // pixels
  int inliers = 0, outline = 0;     // outline points on the circle / in all
  int sphereInliers = 0;            // outline points on the sphere's projected outline
  double frontDepth = 0;            // m, z_f of the apple's points
  bool valid = false;
  bool sphereKept = false;          // the sphere agreed with the outline: its diameter stands
};

struct Apple {
  Eigen::Vector3d centre{0, 0, 0};  // m, camera frame
  double diameter = 0;              // m: the silhouette's when stage 7 measured it, else the sphere's
  double sphereDiameter = 0;        // m, of the sphere of stages 5-6
  SilhouetteCircle silhouette;
  double u = 0, v = 0;              // pixel of the centre (NaN when the frame has no image geometry)
  std::vector<int> members;         // AppleCluster indices merged into this apple
  IndexList indices;                // their points
  int inliers = 0;                  // of the final sphere
};

}  // namespace orchard::apples
