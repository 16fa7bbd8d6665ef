#include "trunks/trunk_cloud.h"

namespace orchard::gui {

std::vector<CylinderMark> trunkMarks(const std::vector<trunks::TrunkDetection>& detections) {
  std::vector<CylinderMark> out;
  out.reserve(detections.size());
  for (const auto& d : detections) out.push_back({d.x, d.y, d.diameter, d.accepted});
  return out;
}

void showTrunkFrame(CloudView& view, const trunks::TrunkFrame& frame) {
  if (!frame.cloud) {
    view.clear();
    return;
  }
  view.setCloud(*frame.cloud, frame.groundFromInput,
                std::vector<std::uint32_t>(frame.ground.indices.begin(), frame.ground.indices.end()));
  view.setDetections(trunkMarks(frame.selection.detections));
}

}  // namespace orchard::gui
