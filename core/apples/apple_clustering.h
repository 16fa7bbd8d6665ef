#pragma once
// Segmentation (paper section 2.2.3): Euclidean clustering of P_r with the
// distance threshold d_th, keeping clusters of at least min_cluster points.
//
// Two implementations give the same clusters (connected components of the
// graph "distance < d_th"):
//   kdtree  pcl::EuclideanClusterExtraction, as the paper (Rusu 2009); any cloud.
//   grid    for organized clouds with pinhole intrinsics: a point q within d of
//           p = (x, y, z) lies within fx d sqrt(1 + (x/z)^2) / (z - d) pixels of
//           p's column (likewise rows), so searching that window of the image
//           grid finds every neighbour the kd-tree finds, without building a tree.
// "auto" takes grid when the frame has intrinsics, else kdtree.
#include <optional>
#include <vector>

#include "apples/apple_types.h"
#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

enum class ClusterMethod { Auto, KdTree, Grid };

struct ClusteringParams {
  double tolerance = 0.003;  // d_th, m (paper: 3 mm)
  int minSize = 165;         // paper: 165 points
  int maxSize = 10000000;
  ClusterMethod method = ClusterMethod::Auto;
  static const ParamBindings<ClusteringParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// Clusters of `indices` (into cloud), largest first (the paper labels by size);
// indices ascending inside each cluster. `grid` may be null.
std::vector<IndexList> euclideanClusters(const PointCloud& cloud, const IndexList& indices,
                                         const ClusteringParams& p, const CameraIntrinsics* grid,
                                         const CancelToken& cancel = {});

std::vector<IndexList> euclideanClustersKdTree(const PointCloud& cloud, const IndexList& indices,
                                               const ClusteringParams& p);
// Requires an organized cloud of the intrinsics' size; throws Error otherwise.
std::vector<IndexList> euclideanClustersGrid(const PointCloud& cloud, const IndexList& indices,
                                             const ClusteringParams& p, const CameraIntrinsics& k,
                                             const CancelToken& cancel = {});

}  // namespace orchard::apples
