#include "trunks/detection_table.h"

#include <QHeaderView>
#include <QSignalBlocker>

namespace orchard::gui {

DetectionTable::DetectionTable(QWidget* parent) : QTableWidget(parent) {
  setColumnCount(6);
  setHorizontalHeaderLabels({"range m", "bearing deg", "x m", "y m", "diameter m", "S_O"});
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setStretchLastSection(true);
  connect(this, &QTableWidget::itemSelectionChanged, this, [this] {
    if (syncing_) return;
    emit detectionSelected(highlightedDetection());
  });
}

void DetectionTable::setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections) {
  const QSignalBlocker block(this);
  clearContents();
  setRowCount(static_cast<int>(detections.size()));
  for (int i = 0; i < rowCount(); ++i) {
    const auto& d = detections[static_cast<std::size_t>(i)];
    const double values[] = {d.range, d.bearingDeg, d.x, d.y, d.diameter, d.score};
    for (int c = 0; c < 6; ++c) {
      auto* item = new QTableWidgetItem(QString::number(values[c], 'f', c == 5 ? 0 : 2));
      item->setForeground(d.accepted ? QColor(20, 140, 20) : QColor(190, 40, 40));
      item->setToolTip(d.accepted ? tr("accepted: a tree") : tr("rejected candidate"));
      setItem(i, c, item);
    }
  }
}

void DetectionTable::highlightDetection(int index) {
  syncing_ = true;
  // Through the selection model: QAbstractItemView::selectRow() depends on
  // focus and current-index state that a hidden or unfocused view lacks.
  if (index >= 0 && index < rowCount())
    selectionModel()->select(model()->index(index, 0),
                             QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  else
    clearSelection();
  syncing_ = false;
}

int DetectionTable::highlightedDetection() const {
  const auto rows = selectionModel() ? selectionModel()->selectedRows() : QModelIndexList{};
  return rows.isEmpty() ? -1 : rows.front().row();
}

}  // namespace orchard::gui
