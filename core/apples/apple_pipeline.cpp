#include "apples/apple_pipeline.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "apples/apple_clustering.h"
#include "apples/apple_filters.h"
#include "apples/apple_silhouette.h"
#include "apples/apple_sphere.h"
#include "apples/apple_split.h"
#include "framework/errors.h"
#include "rgbd/rgbd_io.h"

namespace orchard::apples {

void AppleFrame::setRgbd(std::shared_ptr<const RgbdFrame> frame) {
  if (!frame) throw Error("apple pipeline: no RGB-D frame");
  cloud = std::make_shared<PointCloud>(rgbdToCloud(*frame));
  intrinsics = frame->intrinsics;
  rgbd = std::move(frame);
  cache.inputChanged();
}

void AppleFrame::setCloud(std::shared_ptr<const PointCloud> c) {
  cloud = std::move(c);
  rgbd.reset();
  intrinsics = cloud ? estimateIntrinsics(*cloud) : std::nullopt;
  cache.inputChanged();
}

namespace {

// Each stage gets its typed parameters from the bindings described next to
// it (each key written once, in the stage's own file); what is derived from
// several is computed here.
SplitParams splitParams(const StageParams& v) {
  SplitParams p = SplitParams::bindings().read(v);
  if (p.fruitMin > p.fruitMax)
    throw ParamError(SplitParams::bindings().keyOf(&SplitParams::fruitMin) + " must not exceed " +
                     SplitParams::bindings().keyOf(&SplitParams::fruitMax));
  return p;
}

// The sphere radii allowed: from the expected fruit diameters of stage 4.
SphereFitParams sphereParams(const StageParams& v) {
  SphereFitParams p = SphereFitParams::bindings().read(v);
  const SplitParams split = SplitParams::bindings().read(v);
  p.radiusMin = 0.5 * split.fruitMin * 0.5;
  p.radiusMax = 0.5 * split.fruitMax;
  return p;
}

const CameraIntrinsics* intrinsicsOf(const AppleFrame& f) { return f.intrinsics ? &*f.intrinsics : nullptr; }

std::vector<StageDef<AppleFrame>> stages() {
  std::vector<StageDef<AppleFrame>> s;
  s.push_back({"distance", "1: Distance filter", DistanceFilterParams::specs(), [](StageContext& c, AppleFrame& f) {
                 if (!f.cloud || f.cloud->empty()) throw Error("apple pipeline: the frame has no points");
                 f.distanceKept = distanceFilter(*f.cloud, DistanceFilterParams::bindings().read(c.params), c.cancel);
                 c.report.count("input points", static_cast<double>(f.cloud->size()));
                 c.report.count("P_d points", static_cast<double>(f.distanceKept.size()));
               }});
  s.push_back({"colour", "2: Colour filter", ColorFilterParams::specs(), [](StageContext& c, AppleFrame& f) {
                 f.colorKept = colorFilter(*f.cloud, f.distanceKept, ColorFilterParams::bindings().read(c.params), c.cancel);
                 c.report.count("P_r points", static_cast<double>(f.colorKept.size()));
               }});
  s.push_back({"clusters", "3: Euclidean clustering", ClusteringParams::specs(), [](StageContext& c, AppleFrame& f) {
                 f.clusters = euclideanClusters(*f.cloud, f.colorKept, ClusteringParams::bindings().read(c.params), intrinsicsOf(f), c.cancel);
                 c.report.count("clusters", static_cast<double>(f.clusters.size()));
               }});
  s.push_back({"hough", "4: Circular Hough split", SplitParams::specs(), [](StageContext& c, AppleFrame& f) {
                 SplitResult r = splitClusters(*f.cloud, f.clusters, splitParams(c.params), intrinsicsOf(f), c.cancel);
                 f.clusterDiameters = std::move(r.diameters);
                 f.circles = std::move(r.circles);
                 f.appleClusters = std::move(r.clusters);
                 c.report.count("circles", static_cast<double>(f.circles.size()));
                 c.report.count("apple clusters", static_cast<double>(f.appleClusters.size()));
               }});
  s.push_back({"ransac", "5: RANSAC spheres", SphereFitParams::specs(), [](StageContext& c, AppleFrame& f) {
                 f.spheres = fitSpheres(*f.cloud, f.appleClusters, sphereParams(c.params), c.cancel);
                 int valid = 0;
                 for (const auto& sp : f.spheres) valid += sp.valid;
                 c.report.count("spheres", valid);
               }});
  s.push_back({"merge", "6: Merge overlapping spheres", MergeParams::specs(), [](StageContext& c, AppleFrame& f) {
                 f.apples = mergeApples(*f.cloud, f.appleClusters, f.spheres, MergeParams::bindings().read(c.params),
                                        sphereParams(c.params),
                                        intrinsicsOf(f), c.cancel);
                 c.report.count("apples", static_cast<double>(f.apples.size()));
               }});
  s.push_back({"diameter", "7: Diameter from the silhouette", SilhouetteParams::specs(), [](StageContext& c, AppleFrame& f) {
                 measureDiameters(f.apples, *f.cloud, f.rgbd.get(), intrinsicsOf(f),
                                  ColorFilterParams::bindings().read(c.params), SilhouetteParams::bindings().read(c.params),
                                  c.cancel);
                 int measured = 0;
                 for (const auto& a : f.apples) measured += a.silhouette.valid;
                 c.report.count("silhouettes", measured);
               }});
  return s;
}

nlohmann::json nullable(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

const ApplePipeline& applePipeline() {
  static const ApplePipeline pipeline("apples", stages());
  return pipeline;
}

nlohmann::json appleResultsJson(const AppleFrame& f, const RunReport& report) {
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& a : f.apples) {
    nlohmann::json members = nlohmann::json::array();
    for (int m : a.members) members.push_back(m);
    nlohmann::json silhouette = nullptr;
    if (a.silhouette.valid)
      silhouette = {{"u", a.silhouette.u}, {"v", a.silhouette.v}, {"radius_px", a.silhouette.radius},
                    {"inliers", a.silhouette.inliers}, {"outline", a.silhouette.outline},
                    {"front_depth", a.silhouette.frontDepth}};
    apples.push_back({{"x", a.centre.x()}, {"y", a.centre.y()}, {"z", a.centre.z()}, {"diameter", a.diameter},
                      {"sphere_diameter", a.sphereDiameter},
                      {"u", nullable(a.u)}, {"v", nullable(a.v)}, {"inliers", a.inliers},
                      {"points", a.indices.size()}, {"clusters", members}, {"silhouette", silhouette}});
  }
  nlohmann::json circles = nlohmann::json::array();
  for (const auto& c : f.circles)
    circles.push_back({{"u", c.u}, {"v", c.v}, {"radius", c.radius}, {"cluster", c.cluster}, {"votes", c.votes},
                       {"in_image", c.inImage}});
  nlohmann::json intr = nullptr;
  if (f.intrinsics) {
    const auto& k = *f.intrinsics;
    intr = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height},
            {"estimated_from_cloud", !f.rgbd}};
  }
  nlohmann::json out = {{"apples", apples},
                        {"circles", circles},
                        {"counts",
                         {{"P_d", f.distanceKept.size()}, {"P_r", f.colorKept.size()}, {"clusters", f.clusters.size()},
                          {"apple_clusters", f.appleClusters.size()}, {"apples", f.apples.size()}}},
                        {"intrinsics", intr}};
  addRunReportJson(report, out);
  return out;
}

}  // namespace orchard::apples
