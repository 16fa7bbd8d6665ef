#pragma once
// Post-processing, part 2 (paper section 2.2.4): a RANSAC sphere per apple
// cluster (N = 100 iterations, inlier threshold t = 1 mm, T unspecified: all N
// trials run and the largest consensus set wins), the model re-estimated on its
// inliers; then clusters whose spheres overlap, r_i + r_j > |c_i - c_j|, are
// one apple and are merged (and their union refitted).
//
// Readings where the paper is vague (each tested):
//   * hypotheses outside the radius range [fruit_min/2 * 0.5, fruit_max/2]
//     or with the centre nearer the camera than the cluster's mean depth are
//     rejected: the camera sees the front of a fruit, and a noisy cap otherwise
//     yields huge or inside-out spheres;
//   * re-estimation is a geometric least-squares fit (Gauss-Newton on
//     |p - c| - r) over the inliers, kept when it stays within the radius range;
//   * pieces of one cluster split by the Hough transform are not merged again
//     (merge_split_pieces = false): the CHT has just decided they are different
//     fruits, and touching fruits have r_i + r_j = |c_i - c_j| up to noise, so
//     the literal rule would undo half of the splits at random; nor joined
//     through a third cluster that overlaps both (pairs are merged most
//     overlapping first, refusing a union that would join two such pieces);
//   * merge_margin m asks for r_i + r_j - |c_i - c_j| > m; the paper's rule is
//     m = 0, the default is 10 mm. Touching fruit (bunches) usually reach the
//     merge as two Euclidean clusters -- the sensor loses depth on both rims
//     where they touch, so no 3 mm chain joins them and the Hough split never
//     sees them -- and their spheres then touch too: the overlap is 0 up to the
//     fit's noise (-9 .. +5 mm over 298 touching pairs of 100 synthetic trees),
//     so with m = 0 about half of the pairs merge at random and one fruit is
//     lost. Pieces of one fruit cut apart by a leaf or stem fit nearly the same
//     sphere (overlap ~ a diameter: 62-73 mm on the same trees), so 10 mm keeps
//     the first apart and still merges the second.
#include <cstdint>
#include <vector>

#include "apples/apple_types.h"
#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "framework/rng.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

struct SphereFitParams {
  int iterations = 100;     // N
  double threshold = 0.001; // t, m
  double radiusMin = 0.0125, radiusMax = 0.05;  // from fruit_min/fruit_max, see above
  bool refine = true;
  std::uint64_t seed = 1;
  static const ParamBindings<SphereFitParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

struct MergeParams {
  double margin = 0.010;  // m; paper: 0 (see above)
  bool mergeSplitPieces = false;
  static const ParamBindings<MergeParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// RANSAC sphere on the points; `rng` drives the minimal samples. invalid when
// fewer than 4 points or no hypothesis satisfies the limits.
Sphere fitSphereRansac(const PointCloud& cloud, const IndexList& indices, const SphereFitParams& p, Rng& rng);

// One sphere per cluster; cluster c uses Rng::stream(seed, c), so a cluster's
// sphere does not depend on the others.
std::vector<Sphere> fitSpheres(const PointCloud& cloud, const std::vector<AppleCluster>& clusters,
                               const SphereFitParams& p, const CancelToken& cancel = {});

// Groups clusters by the overlap rule (transitively), refits each merged group
// and returns the apples (clusters with an invalid sphere are dropped). The
// pixel of an apple is its centre projected with k, else (organized cloud) the
// mean pixel of its points, else NaN.
std::vector<Apple> mergeApples(const PointCloud& cloud, const std::vector<AppleCluster>& clusters,
                               const std::vector<Sphere>& spheres, const MergeParams& mp,
                               const SphereFitParams& fit, const CameraIntrinsics* k,
                               const CancelToken& cancel = {});

}  // namespace orchard::apples
