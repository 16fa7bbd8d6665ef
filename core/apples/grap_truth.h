#pragma once
// Ground truth of the GRAP (UdL) Azure Kinect apple recordings
// (GRAP-UdL-AT/ak_sw_benchmarker): per frame STEM_C.png,
//   STEM_C_annotations.csv   index, x_topleft, y_topleft, width, height, object_id (no header)
//   labelmap_apples_id.json  [{"object_id", "object_name"}]: object_id -> fruit id
//   fruit_measures*.csv, CALIBRATION_SPHERES*.csv
//                            ';'-separated: fruit_id, lab.o_caliber_mm (caliper
//                            diameter), lab.occluded (YES/NO, optional)
//   STEM_C_mask.png          fruit pixels (optional)
// Each box becomes an AppleTruth with the caliper diameter, kind "ball" for the
// reference spheres (BALL_060, BALL_120) else "red", visibility from
// lab.occluded, and a centre estimated from the depth (centreKnown = false):
// the median depth of the box's mask pixels (all box pixels without a mask)
// plus the caliper radius, at the box centre's ray.
#include <string>
#include <vector>

#include "annotation/apple_truth.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

struct GrapTruthFiles {
  std::string annotations, labelmap, mask;  // mask may be empty
  std::vector<std::string> measures;
  bool complete() const { return !annotations.empty() && !labelmap.empty() && !measures.empty(); }
};

// The files beside a GRAP colour frame (STEM_C.png); missing ones stay empty.
GrapTruthFiles findGrapTruthFiles(const std::string& colorFramePath);

// Throws IoError naming the file (and line) on malformed or inconsistent files.
// `frame` (may be null) provides depth and intrinsics for the centre estimate.
AppleTruthList loadGrapTruth(const GrapTruthFiles& files, const RgbdFrame* frame);

}  // namespace orchard::apples
