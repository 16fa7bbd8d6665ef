#include "trunks/selection_link.h"

#include "common/cloud_view.h"
#include "trunks/detection_table.h"
#include "trunks/polar_view.h"

namespace orchard::gui {

SelectionLink::SelectionLink(PolarView* polar, DetectionTable* table, CloudView* cloud, QObject* parent)
    : QObject(parent), polar_(polar), table_(table), cloud_(cloud) {
  connect(polar_, &PolarView::detectionSelected, this, [this](int i) { select(i, polar_); });
  connect(table_, &DetectionTable::detectionSelected, this, [this](int i) { select(i, table_); });
  connect(cloud_, &CloudView::detectionPicked, this, [this](int i) { select(i, cloud_); });
}

void SelectionLink::select(int detection, QObject* source) {
  selected_ = detection;
  if (source != polar_) polar_->highlightDetection(detection);
  if (source != table_) table_->highlightDetection(detection);
  if (source != cloud_) cloud_->highlight(detection);
  emit selectionChanged(detection);
}

}  // namespace orchard::gui
