#pragma once
// The detections of the shown run as a table (status, range, bearing, x, y,
// diameter, S_O, the tests a rejected one failed); one of the three linked views of a detection with the
// polar and 3D views. Once the frame is scored, each accepted detection's
// status says whether it matched the ground truth or is a false positive,
// and the truths nothing matched follow as "missed truth" rows; a filter
// above the table lists only some of them (e.g. the errors).
#include <QTableWidget>
#include <optional>
#include <vector>

#include "annotation/frame_truth.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_types.h"

namespace orchard::gui {

class StatusFilter;

class DetectionTable : public QTableWidget {
  Q_OBJECT

 public:
  static constexpr int kStatusColumn = 0;
  static constexpr int kRejectedByColumn = 7;  // which of stage 6's tests failed
  static constexpr int kColumns = 8;

  explicit DetectionTable(QWidget* parent = nullptr);
  // Status accepted / rejected until the frame is scored (setScore).
  void setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections);
  // The open frame's evaluation (of the accepted detections, in order) and its
  // truth; nullopt: not scored (no ground truth), statuses accepted / rejected.
  void setScore(const std::optional<orchard::TrunkEvaluation>& evaluation, const orchard::FrameTruth& truth);
  // Selects a row without emitting detectionSelected (the caller is the source).
  void highlightDetection(int index);
  int highlightedDetection() const;
  int detectionCount() const { return static_cast<int>(detections_.size()); }
  // The filter bar's combo box (owned by the table's page, see page()).
  StatusFilter* filter() const { return filter_; }
  // The table under its filter bar: what the Detections tab shows.
  QWidget* page();

 signals:
  void detectionSelected(int index);  // -1: cleared, or a missed-truth row
  void truthSelected(int index);      // a missed-truth row: the truth's index

 private:
  void fill(const std::vector<int>& detectionStatus, const std::vector<int>& missed, const orchard::FrameTruth* truth);

  std::vector<orchard::trunks::TrunkDetection> detections_;
  StatusFilter* filter_ = nullptr;
  QWidget* page_ = nullptr;
  bool syncing_ = false;
};

}  // namespace orchard::gui
