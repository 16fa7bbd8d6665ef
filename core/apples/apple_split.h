#pragma once
// Post-processing, part 1 (paper section 2.2.4): a cluster whose largest
// point-to-point distance reaches D_max holds more than one apple. Its points
// are drawn into a binary image and the circular Hough transform (OpenCV
// HoughCircles) finds one circle per apple, with the radius range from the
// expected fruit diameters at the cluster's distance: r = f (D / 2) / z.
//
// Where the paper is vague, the reading taken (and tested):
//   * the image is the colour image's own pixel grid when the frame has
//     intrinsics (an organized RGB-D cloud), else an orthographic x-y view at
//     1 mm per pixel; small gaps are closed (3x3 closing) before the transform;
//   * circles are taken strongest first; one whose centre lies inside a circle
//     already taken, or whose disc is less than min_coverage filled by the
//     cluster, is dropped (Hough finds echoes of the same fruit);
//   * with two or more circles each point goes to the circle it is nearest to
//     relative to the radius, up to 1.25 radii; the rest (stems, leaf edges)
//     are dropped, as are pieces smaller than min_cluster; with fewer than two
//     circles the cluster stays whole (better one apple than none).
#include <vector>

#include "apples/apple_types.h"
#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

struct SplitParams {
  double dMax = 0.10;       // D_max, m: the paper gives no value; a large apple is < 100 mm
  double fruitMin = 0.05;   // expected fruit diameters, m (Hough radius range)
  double fruitMax = 0.09;  // GRAP's largest apple is 83 mm; Gala/Fuji rarely exceed 90 mm
  double houghVotes = 0.15;  // accumulator threshold, as a fraction of the smallest circle's circumference
  double houghDp = 2;        // OpenCV's dp
  double separation = 0.8;   // centres >= separation (r_i + r_j) apart
  double minCoverage = 0.7;
  int minPiece = 165;       // min_cluster of the clustering stage
  static const ParamBindings<SplitParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

struct SplitResult {
  std::vector<double> diameters;       // largest point distance of each Euclidean cluster, m
  std::vector<HoughCircle> circles;    // accepted circles of every split cluster
  std::vector<AppleCluster> clusters;  // the clusters after splitting
};

// Largest distance between two points of the set (exact: pairs are visited by
// decreasing distance from the centroid and pruned by the triangle inequality).
double maxPointDistance(const PointCloud& cloud, const IndexList& indices);

// `k` (may be null) gives the image geometry of an organized cloud.
SplitResult splitClusters(const PointCloud& cloud, const std::vector<IndexList>& clusters, const SplitParams& p,
                          const CameraIntrinsics* k, const CancelToken& cancel = {});

}  // namespace orchard::apples
