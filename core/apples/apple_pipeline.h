#pragma once
// The apple pipeline of "Detection of red and bicoloured apples on tree with an
// RGB-D camera" (Biosystems Engineering, 2016), stage by stage (Table 4's phases):
//   1 distance   distance filter: the near tree row            -> P_d
//   2 colour     decision functions d1, d2 on normalised r, g   -> P_r
//   3 clusters   Euclidean clustering, d_th = 3 mm, >= 165 pts
//   4 hough      clusters with max distance >= D_max split by the circular Hough transform
//   5 ransac     RANSAC sphere per cluster: 100 iterations, t = 1 mm
//   6 merge      clusters with r_i + r_j > |c_i - c_j| merged   -> apples
//   7 diameter   (ours) each apple's diameter from its colour outline at its
//                depth; `diameter_from = sphere` keeps stage 5's (the paper)
// Defaults are the paper's; where it gives no value or is vague the choice is
// documented next to the stage (apple_filters.h, apple_split.h, apple_sphere.h,
// apple_silhouette.h).
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "apples/apple_types.h"
#include "framework/cloud.h"
#include "framework/pipeline.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

// One frame: its input and every stage's output (the pipeline's cache).
struct AppleFrame {
  std::shared_ptr<const PointCloud> cloud;  // camera frame; organized when from an RGB-D frame
  std::shared_ptr<const RgbdFrame> rgbd;    // the images, when the frame came from them
  std::optional<CameraIntrinsics> intrinsics;  // from rgbd, else estimated from an organized cloud
  StageCache cache;

  IndexList distanceKept;             // 1: P_d (indices into cloud)
  IndexList colorKept;                // 2: P_r
  std::vector<IndexList> clusters;    // 3: Euclidean clusters, largest first
  std::vector<double> clusterDiameters;  // 4: largest point distance of each cluster, m
  std::vector<HoughCircle> circles;   // 4: circles of the split clusters
  std::vector<AppleCluster> appleClusters;  // 4: clusters after splitting
  std::vector<Sphere> spheres;        // 5: one per apple cluster
  std::vector<Apple> apples;          // 6: after merging

  // Builds the organized cloud from the images.
  void setRgbd(std::shared_ptr<const RgbdFrame> frame);
  // A cloud alone; intrinsics are estimated when it is an organized pinhole image.
  void setCloud(std::shared_ptr<const PointCloud> c);
};

using ApplePipeline = Pipeline<AppleFrame>;

const ApplePipeline& applePipeline();

// {"apples": [{x, y, z, diameter, u, v, inliers, points, clusters}], "counts":
//  {...}, "stages": [...], "timings_ms": {stage: ms, "total"}, "intrinsics": {...} | null}
nlohmann::json appleResultsJson(const AppleFrame& frame, const RunReport& report);

}  // namespace orchard::apples
