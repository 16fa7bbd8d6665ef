#include "stereo_trunks/stereo_trunks_pipeline.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "stereo/stereo_calibration.h"

namespace orchard::stereo_trunks {
namespace {

// "3: Random sampling" for the trunk pipeline's "1: Random sampling".
std::string renumbered(const std::string& label, int number) {
  const auto colon = label.find(": ");
  return std::to_string(number) + ": " + (colon == std::string::npos ? label : label.substr(colon + 2));
}

// The stereo pipeline's matcher parameters, but SGBM by default: the stereo
// pipeline's GF matches trunk segments best (ISCC Table III), yet on a whole
// orchard image its scattered far disparities make false trunks (5-10 m
// precision 0.51 against SGBM's 0.98 on rendered orchards 5101-5120; chosen on
// seeds 6001-6012, README "The stereo-trunks chain").
ParamSpecList chainDisparitySpecs() {
  ParamSpecList specs = stereo::wholeImageDisparitySpecs();
  for (ParamSpec& p : specs)
    if (p.key == "matcher") {
      const auto sgbm = std::find(p.choices.begin(), p.choices.end(), "sgbm");
      if (sgbm != p.choices.end()) p.defaultValue = static_cast<double>(sgbm - p.choices.begin());
    }
  return specs;
}

std::vector<StageDef<ChainFrame>> stages() {
  std::vector<StageDef<ChainFrame>> s;
  s.push_back({"disparity", "1: Disparity (whole image)", chainDisparitySpecs(),
               [](StageContext& c, ChainFrame& f) {
                 if (!f.input) throw Error("stereo-trunks: no stereo pair");
                 stereo::matchWholeImage(c, f.stereo);
               }});
  s.push_back({"points", "2: Disparity to points", {}, [](StageContext& c, ChainFrame& f) {
                 if (!f.input->calibration)
                   throw IoError(f.input->name,
                                 "has no calibration: points need the rig's focal length and baseline "
                                 "(give --calib, or put calib.yml beside the images)");
                 auto cloud = std::make_shared<PointCloud>(
                     stereo::disparityToCloud(f.stereo.disparity[0], f.input->left, *f.input->calibration));
                 cloud->source = f.input->name + " (" + f.stereo.matcher + ")";
                 c.report.count("points", static_cast<double>(cloud->countFinite()));
                 f.cloud = cloud;
                 f.trunk.setCloud(std::move(cloud));
               }});
  // The trunk pipeline's stages as they are, on the chain's cloud.
  const auto& trunkStages = trunks::trunkPipeline().stages();
  for (std::size_t k = 0; k < trunkStages.size(); ++k)
    s.push_back({trunkStages[k].id, renumbered(trunkStages[k].label, static_cast<int>(k) + 1 + kFirstTrunkStage),
                 trunkStages[k].params, [k](StageContext& c, ChainFrame& f) {
                   trunks::trunkPipeline().stages()[k].run(c, f.trunk);
                 }});
  return s;
}

}  // namespace

const ChainPipeline& stereoTrunksPipeline() {
  static const ChainPipeline pipeline("stereo-trunks", stages());
  return pipeline;
}

nlohmann::json chainResultsJson(const ChainFrame& f, const RunReport& report) {
  nlohmann::json out = trunks::trunkResultsJson(f.trunk, report);
  out["matcher"] = f.stereo.matcher;
  out["disparities_searched"] = f.stereo.numDisparities;
  out["cloud_points"] = f.cloud ? f.cloud->countFinite() : 0;
  return out;
}

}  // namespace orchard::stereo_trunks
