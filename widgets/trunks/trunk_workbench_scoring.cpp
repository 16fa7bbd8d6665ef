// What the trunk workbench adds to the shared scoring: the open frame scored
// (accepted detections against the annotated trunks), its misses and false
// positives by range, and jumping to one in the polar and top-down views.
#include <cmath>

#include "common/annotation_document.h"
#include "trunks/annotation_tool.h"
#include "trunks/detection_table.h"
#include "trunks/polar_view.h"
#include "trunks/top_down_view.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_workbench.h"

namespace orchard::gui {

std::optional<orchard::Evaluation> TrunkWorkbench::evaluateOpenFrame() const {
  if (!snapshot_ || doc_->truth().trunks.empty()) return std::nullopt;
  return orchard::Evaluation(orchard::evaluateTrunks(trunks::acceptedTrunks(snapshot_->selection.detections), doc_->truth()));
}

void TrunkWorkbench::frameScored(const orchard::Evaluation* e) {
  table_->setScore(e ? std::optional(std::any_cast<const orchard::TrunkEvaluation&>(*e)) : std::nullopt, doc_->truth());
}

std::vector<MetricsPanel::ErrorItem> trunkErrorItems(const orchard::TrunkEvaluation& e,
                                                     const std::vector<orchard::DetectedTrunk>& accepted,
                                                     const orchard::FrameTruth& truth) {
  std::vector<MetricsPanel::ErrorItem> out;
  const auto add = [&out](const QString& what, double x, double y, bool missed, int index) {
    // Nearest first: near-range errors are the ones Table II weighs most.
    const double range = std::hypot(x, y);
    out.push_back({QStringLiteral("%1 at x=%2, y=%3, %4 m").arg(what).arg(x, 0, 'f', 2).arg(y, 0, 'f', 2).arg(range, 0, 'f', 1),
                   x, y, missed, index, range});
  };
  for (int i : e.missed)
    if (i >= 0 && i < static_cast<int>(truth.trunks.size()))
      add(TrunkWorkbench::tr("missed trunk"), truth.trunks[static_cast<std::size_t>(i)].x,
          truth.trunks[static_cast<std::size_t>(i)].y, true, i);
  for (int i : e.falsePositives)
    if (i >= 0 && i < static_cast<int>(accepted.size()))
      add(TrunkWorkbench::tr("false positive"), accepted[static_cast<std::size_t>(i)].x,
          accepted[static_cast<std::size_t>(i)].y, false, i);
  return out;
}

std::vector<MetricsPanel::ErrorItem> TrunkWorkbench::frameErrors(const orchard::Evaluation& evaluation) const {
  return trunkErrorItems(std::any_cast<const orchard::TrunkEvaluation&>(evaluation),
                         trunks::acceptedTrunks(snapshot_->selection.detections), doc_->truth());
}

void TrunkWorkbench::jumpTo(const MetricsPanel::ErrorItem& error) {
  polar_->centreOnGround(error.x, error.y);
  topDown_->centreOnGround(error.x, error.y);
  if (error.missed) {
    tool_->selectTruth(error.index);
    return;
  }
  // index counts accepted detections; the views count all of them.
  int seen = -1;
  const auto& dets = snapshot_ ? snapshot_->selection.detections : std::vector<trunks::TrunkDetection>{};
  for (std::size_t i = 0; i < dets.size(); ++i)
    if (dets[i].accepted && ++seen == error.index) emit polar_->detectionSelected(static_cast<int>(i));
}

}  // namespace orchard::gui
