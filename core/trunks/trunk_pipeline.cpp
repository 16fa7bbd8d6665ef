#include "trunks/trunk_pipeline.h"

#include <nlohmann/json.hpp>

#include "framework/cloud.h"
#include "framework/errors.h"
#include "trunks/concavity.h"
#include "trunks/ground_plane.h"
#include "trunks/polar_images.h"
#include "trunks/rejection.h"
#include "trunks/sampling.h"

namespace orchard::trunks {
namespace {

// Each stage gets its typed parameters from the bindings described next to
// it (each key written once, in the stage's own file).
std::vector<StageDef<TrunkFrame>> stages() {
  std::vector<StageDef<TrunkFrame>> s;
  s.push_back({"sampling", "1: Random sampling", SamplingParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 if (!f.cloud || f.cloud->empty()) throw Error("trunk pipeline: the frame has no points");
                 f.sample = randomSample(*f.cloud, SamplingParams::bindings().read(c.params), c.cancel, &f.finitePoints, &f.sampleDraw);
                 c.report.count("input points", static_cast<double>(f.cloud->size()));
                 c.report.count("sampled points", static_cast<double>(f.sample.size()));
               }});
  s.push_back({"ground", "2: RANSAC", GroundPlaneParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 const GroundPlaneParams p = GroundPlaneParams::bindings().read(c.params);
                 f.plane = fitGroundPlane(f.sample, p, c.cancel, &f.sampleDraw);
                 f.groundFromInput = groundFromInput(f.plane, p.frame);
                 c.report.count("plane inliers", f.plane.sampleInliers);
                 c.report.count("sensor height m", f.plane.d);
               }});
  s.push_back({"extract", "3: Extract plane and rotate", GroundExtractParams::specs(),
               [](StageContext& c, TrunkFrame& f) {
                 const GroundExtractParams p = GroundExtractParams::bindings().read(c.params);
                 f.ground = extractGround(*f.cloud, f.sample, f.groundFromInput, p, c.cancel, &f.sampleDraw);
                 c.report.count("ground points", static_cast<double>(f.ground.indices.size()));
                 if (f.ground.terrain.fitPoints > 0)
                   c.report.count("terrain span m", f.ground.terrain.hi - f.ground.terrain.lo);
                 f.sampling = p.measureSampling
                                  ? measureSamplingDensity(f.ground, f.plane.d, p.tP,
                                                           static_cast<double>(f.sample.size()) /
                                                               std::max<std::size_t>(1, f.finitePoints),
                                                           &f.sampleDraw)
                                  : SamplingDensity{};
                 if (f.sampling.known())
                   c.report.count("input spacing at 5 m deg", f.sampling.inputSpacingDeg(5));
               }});
  s.push_back({"polar", "4: Polar images", PolarParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 f.polar = buildPolarImages(f.ground.polar, f.plane.d, PolarParams::bindings().read(c.params), c.cancel,
                                            &f.ground.fov, &f.sampling);
                 c.report.count("filled pixels", f.polar.back().filledPixels);
                 const PolarGeometry& g = f.polar.back().geometry;
                 c.report.count("image range m", g.rows * g.mu);  // max_range, or the sensor's reach
               }});
  s.push_back({"concavity", "5: Concavity detection", ConcavityParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 f.concavity = detectConcavities(f.polar, ConcavityParams::bindings().read(c.params), c.cancel);
                 std::size_t coins = 0;
                 for (const auto& L : f.concavity) coins += L.coins.size();
                 c.report.count("coins", static_cast<double>(coins));
                 c.report.count("stuck in I_N", static_cast<double>(f.concavity.back().finals.size()));
               }});
  s.push_back({"selection", "6: Select tree", SelectionParams::specs(), [](StageContext& c, TrunkFrame& f) {
                 f.selection = selectTrees(f.concavity.back().finals, f.polar.back(), f.ground, f.sampling,
                                           SelectionParams::bindings().read(c.params), c.cancel);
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
                    {"accepted", d.accepted}, {"rejected_by", rejectionKeys(d.rejectedBy)}, {"coins", d.coins},
                    {"trunk_points", d.trunkPoints}, {"rise_share", d.riseShare}, {"row", d.row}, {"col", d.col}});
  const auto& n = f.plane.normal;
  nlohmann::json out = {{"detections", dets},
                        {"ground_plane", {{"normal", {n.x(), n.y(), n.z()}}, {"d", f.plane.d}, {"rms", f.plane.rms}}}};
  addRunReportJson(report, out);
  return out;
}

}  // namespace orchard::trunks
