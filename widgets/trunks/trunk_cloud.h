#pragma once
// The trunk pipeline's frame in the shared 3D view: the cloud in the ground
// frame with XYZ_P coloured as ground, and the detections as cylinders.
#include <vector>

#include "common/cloud_view.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::gui {

std::vector<CylinderMark> trunkMarks(const std::vector<trunks::TrunkDetection>& detections);
// The parts that exist: a frame before stage 2 shows the raw cloud; no cloud clears the view.
void showTrunkFrame(CloudView& view, const trunks::TrunkFrame& frame);

}  // namespace orchard::gui
