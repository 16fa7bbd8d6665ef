#pragma once
// The detections of the shown run as a table (range, bearing, diameter, S_O,
// accepted); one of the three linked views of a detection with the polar and
// 3D views.
#include <QTableWidget>
#include <vector>

#include "trunks/trunk_types.h"

namespace orchard::gui {

class DetectionTable : public QTableWidget {
  Q_OBJECT

 public:
  explicit DetectionTable(QWidget* parent = nullptr);
  void setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections);
  // Selects a row without emitting detectionSelected (the caller is the source).
  void highlightDetection(int index);
  int highlightedDetection() const;

 signals:
  void detectionSelected(int index);  // -1: cleared

 private:
  bool syncing_ = false;
};

}  // namespace orchard::gui
