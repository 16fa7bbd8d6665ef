#pragma once
// The trunk pipeline of Durand-Petiteville et al. (RA-L 2018), stage by stage:
//   1 sampling   random sampling XYZ -> XYZ_S
//   2 ground     RANSAC ground plane on XYZ_S, least-squares refit
//   3 extract    XYZ_P (points within T_p of the plane) in the ground frame
//   4 polar      N polar images of XYZ_P
//   5 concavity  coin dropping (Algorithms 1-4)
//   6 selection  density map M_D, occupancy score S_O > T_O
// Defaults are the paper's where it gives them and our robust choices where a
// literal reading fails on realistic data; the preset "paper" restores the
// literal behaviour (resources/presets/trunks-paper.json).
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "framework/pipeline.h"
#include "trunks/ground_extract.h"
#include "trunks/sampling_density.h"
#include "trunks/tree_selection.h"
#include "trunks/trunk_types.h"

namespace orchard {
struct PointCloud;
}

namespace orchard::trunks {

// One frame: its input cloud and every stage's output (the pipeline's cache).
struct TrunkFrame {
  std::shared_ptr<const PointCloud> cloud;
  StageCache cache;

  std::vector<Eigen::Vector3f> sample;  // 1: XYZ_S
  std::size_t finitePoints = 0;          // 1: finite points of the input
  std::vector<std::uint32_t> sampleDraw; // 1: each sample point's draw (point_draw.h)
  GroundPlane plane;                     // 2
  Eigen::Isometry3f groundFromInput = Eigen::Isometry3f::Identity();  // 2
  ExtractedGround ground;                // 3: XYZ_P and XYZ_S in polar ground coordinates
  SamplingDensity sampling;              // 3: the cloud's angular spacing by range (unknown when off)
  std::vector<PolarImage> polar;         // 4: I_1 .. I_N
  std::vector<ConcavityLevel> concavity; // 5: coins per image
  Selection selection;                   // 6: M_D and detections

  void setCloud(std::shared_ptr<const PointCloud> c) {
    cloud = std::move(c);
    cache.inputChanged();
  }
};

using TrunkPipeline = Pipeline<TrunkFrame>;

// The pipeline definition (stages and their parameter descriptions).
const TrunkPipeline& trunkPipeline();

// Results as JSON: detections [{x, y, range, bearing_deg, diameter, score,
// raw_score, accepted, coins}], ground plane, counts and timings_ms per stage.
nlohmann::json trunkResultsJson(const TrunkFrame& frame, const RunReport& report);

}  // namespace orchard::trunks
