#include "trunks/trunk_pipeline.h"

#include <nlohmann/json.hpp>

#include "framework/cloud.h"
#include "framework/errors.h"
#include "trunks/concavity.h"
#include "trunks/ground_plane.h"
#include "trunks/polar_images.h"
#include "trunks/sampling.h"

namespace orchard::trunks {
namespace {

// Each stage reads its typed parameters from the stage's view of the set; the
// specs are described once, in the stage's own file.
SamplingParams samplingParams(const StageParams& v) {
  SamplingParams p;
  p.seed = static_cast<std::uint64_t>(v.integer("seed"));
  p.sampleSize = static_cast<int>(v.integer("sample_size"));
  return p;
}

GroundPlaneParams groundParams(const StageParams& v) {
  GroundPlaneParams p;
  p.frame = v.choice("input_frame") == "optical" ? InputFrame::Optical : InputFrame::Body;
  p.iterations = static_cast<int>(v.integer("ransac_iterations"));
  p.threshold = v.real("ransac_threshold");
  p.scorePoints = static_cast<int>(v.integer("ransac_score_points"));
  p.maxTiltDeg = v.real("max_tilt");
  p.refit = v.flag("ransac_refit");
  p.seed = static_cast<std::uint64_t>(v.integer("seed"));
  return p;
}

PolarParams polarParams(const StageParams& v) {
  PolarParams p;
  p.maxRange = v.real("max_range");
  p.levels = static_cast<int>(v.integer("levels"));
  p.muCoarse = v.real("mu_1");
  p.thetaCoarse = v.real("theta_1");
  p.muFine = v.real("mu_n");
  p.thetaFine = v.real("theta_n");
  p.holeAngle = v.real("hole_angle");
  p.lateralFillDeg = v.real("lateral_fill");
  p.fovWall = v.flag("fov_wall");
  return p;
}

SelectionParams selectionParams(const StageParams& v) {
  SelectionParams p;
  p.kO = static_cast<int>(v.integer("k_o"));
  p.tO = v.real("t_o");
  p.density = v.choice("density_points") == "all" ? DensityPoints::All : DensityPoints::AboveGround;
  p.rangeExponent = v.real("range_exponent");
  p.referenceRange = v.real("reference_range");
  p.mergeDistance = v.real("merge_distance");
  p.position = v.choice("position") == "shadow_edge" ? TrunkPosition::ShadowEdge : TrunkPosition::TrunkCentre;
  p.maxDiameter = v.real("max_diameter");
  p.minDiameter = v.real("min_diameter");
  p.tP = v.real("t_p");
  p.trunkZoneLow = v.real("trunk_zone_low");
  p.trunkZoneHigh = v.real("trunk_zone_high");
  p.refineWindow = v.real("refine_window");
  return p;
}

std::vector<StageDef<TrunkFrame>> stages() {
  std::vector<StageDef<TrunkFrame>> s;
  s.push_back({"sampling", "1: Random sampling", SamplingParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 if (!f.cloud || f.cloud->empty()) throw Error("trunk pipeline: the frame has no points");
                 f.sample = randomSample(*f.cloud, samplingParams(c.params), c.cancel);
                 c.report.count("input points", static_cast<double>(f.cloud->size()));
                 c.report.count("sampled points", static_cast<double>(f.sample.size()));
               }});
  s.push_back({"ground", "2: RANSAC", GroundPlaneParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 const GroundPlaneParams p = groundParams(c.params);
                 f.plane = fitGroundPlane(f.sample, p, c.cancel);
                 f.groundFromInput = groundFromInput(f.plane, p.frame);
                 c.report.count("plane inliers", f.plane.sampleInliers);
                 c.report.count("sensor height m", f.plane.d);
               }});
  s.push_back({"extract", "3: Extract plane and rotate", GroundExtractParams::specs(),
               [](StageContext& c, TrunkFrame& f) {
                 GroundExtractParams p;
                 p.tP = c.params.real("t_p");
                 f.ground = extractGround(*f.cloud, f.sample, f.groundFromInput, p, c.cancel);
                 c.report.count("ground points", static_cast<double>(f.ground.indices.size()));
               }});
  s.push_back({"polar", "4: Polar images", PolarParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 f.polar = buildPolarImages(f.ground.polar, f.plane.d, polarParams(c.params), c.cancel, &f.ground.fov);
                 c.report.count("filled pixels", f.polar.back().filledPixels);
               }});
  s.push_back({"concavity", "5: Concavity detection", ConcavityParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 ConcavityParams p;
                 p.seed = static_cast<std::uint64_t>(c.params.integer("seed"));
                 p.coinsPerFinal = static_cast<int>(c.params.integer("coins_per_final"));
                 p.coinsPerColumn = static_cast<int>(c.params.integer("coins_per_column"));
                 f.concavity = detectConcavities(f.polar, p, c.cancel);
                 std::size_t coins = 0;
                 for (const auto& L : f.concavity) coins += L.coins.size();
                 c.report.count("coins", static_cast<double>(coins));
                 c.report.count("stuck in I_N", static_cast<double>(f.concavity.back().finals.size()));
               }});
  s.push_back({"selection", "6: Select tree", SelectionParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 f.selection = selectTrees(f.concavity.back().finals, f.polar.back(), f.ground,
                                           selectionParams(c.params), c.cancel);
                 int trees = 0;
                 for (const auto& d : f.selection.detections) trees += d.accepted;
                 c.report.count("candidates", static_cast<double>(f.selection.detections.size()));
                 c.report.count("trees", trees);
               }});
  return s;
}

}  // namespace

const TrunkPipeline& trunkPipeline() {
  static const TrunkPipeline pipeline("trunks", stages());
  return pipeline;
}

nlohmann::json trunkResultsJson(const TrunkFrame& f, const RunReport& report) {
  nlohmann::json dets = nlohmann::json::array();
  for (const auto& d : f.selection.detections)
    dets.push_back({{"x", d.x}, {"y", d.y}, {"range", d.range}, {"bearing_deg", d.bearingDeg},
                    {"diameter", d.diameter}, {"score", d.score}, {"raw_score", d.rawScore},
                    {"accepted", d.accepted}, {"coins", d.coins}, {"trunk_points", d.trunkPoints}, {"row", d.row}, {"col", d.col}});
  const auto& n = f.plane.normal;
  nlohmann::json out = {{"detections", dets},
                        {"ground_plane", {{"normal", {n.x(), n.y(), n.z()}}, {"d", f.plane.d}, {"rms", f.plane.rms}}}};
  addRunReportJson(report, out);
  return out;
}

}  // namespace orchard::trunks
