#include "trunks/detection_table.h"

#include <QHeaderView>
#include <QSignalBlocker>
#include <cmath>

#include "common/detection_status.h"
#include "trunks/rejection_text.h"

namespace orchard::gui {

DetectionTable::DetectionTable(QWidget* parent) : QTableWidget(parent) {
  setColumnCount(kColumns);
  setHorizontalHeaderLabels({"status", "range m", "bearing deg", "x m", "y m", "diameter m", "S_O", "rejected by"});
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setStretchLastSection(true);
  filter_ = new StatusFilter(this, kStatusColumn);
  connect(this, &QTableWidget::itemSelectionChanged, this, [this] {
    if (syncing_) return;
    const auto rows = selectionModel()->selectedRows();
    const int row = rows.isEmpty() ? -1 : rows.front().row();
    emit detectionSelected(highlightedDetection());
    if (row >= detectionCount())
      if (const QTableWidgetItem* item = this->item(row, 1)) emit truthSelected(item->data(Qt::UserRole).toInt());
  });
}

QWidget* DetectionTable::page() {
  if (!page_) page_ = tableWithFilter(this, filter_);
  return page_;
}

void DetectionTable::setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections) {
  detections_ = detections;
  std::vector<int> status;
  for (const auto& d : detections_)
    status.push_back(static_cast<int>(d.accepted ? DetectionStatus::Accepted : DetectionStatus::Rejected));
  fill(status, {}, nullptr);
}

void DetectionTable::setScore(const std::optional<orchard::TrunkEvaluation>& e, const orchard::FrameTruth& truth) {
  std::vector<int> status;
  std::vector<int> acceptedRow;  // the evaluation counts accepted detections only
  for (std::size_t i = 0; i < detections_.size(); ++i) {
    const bool accepted = detections_[i].accepted;
    status.push_back(static_cast<int>(accepted ? DetectionStatus::Accepted : DetectionStatus::Rejected));
    if (accepted) acceptedRow.push_back(static_cast<int>(i));
  }
  if (!e) return fill(status, {}, nullptr);
  const auto mark = [&](int accepted, DetectionStatus s) {
    if (accepted >= 0 && accepted < static_cast<int>(acceptedRow.size()))
      status[static_cast<std::size_t>(acceptedRow[static_cast<std::size_t>(accepted)])] = static_cast<int>(s);
  };
  for (const auto& m : e->matches) mark(m.detection, DetectionStatus::Matched);
  for (const auto& m : e->ignoredMatches) mark(m.detection, DetectionStatus::DontCare);
  for (int i : e->falsePositives) mark(i, DetectionStatus::FalsePositive);
  fill(status, e->missed, &truth);
}

void DetectionTable::fill(const std::vector<int>& status, const std::vector<int>& missed, const orchard::FrameTruth* truth) {
  const int selected = highlightedDetection();
  const QSignalBlocker block(this);
  clearContents();
  std::vector<int> missedRows;
  if (truth)
    for (int i : missed)
      if (i >= 0 && i < static_cast<int>(truth->trunks.size())) missedRows.push_back(i);
  setRowCount(detectionCount() + static_cast<int>(missedRows.size()));
  const auto put = [this](int row, DetectionStatus s, const double (&values)[6]) {
    setItem(row, kStatusColumn, statusItem(s));
    for (int c = 0; c < 6; ++c) {
      auto* item = new QTableWidgetItem(std::isfinite(values[c]) ? QString::number(values[c], 'f', c == 5 ? 0 : 2)
                                                                 : QStringLiteral("–"));
      item->setForeground(statusColour(s));
      item->setToolTip(statusHelp(s));
      setItem(row, c + 1, item);
    }
  };
  for (int i = 0; i < detectionCount(); ++i) {
    const auto& d = detections_[static_cast<std::size_t>(i)];
    const auto s = static_cast<DetectionStatus>(status[static_cast<std::size_t>(i)]);
    put(i, s, {d.range, d.bearingDeg, d.x, d.y, d.diameter, d.score});
    const QString why = rejectionDetail(d);  // which of stage 6's tests turned it down
    auto* item = new QTableWidgetItem(why);
    item->setForeground(statusColour(s));
    item->setToolTip(why.isEmpty() ? statusHelp(s) : why);
    setItem(i, kRejectedByColumn, item);
  }
  for (std::size_t k = 0; k < missedRows.size(); ++k) {
    const auto& t = truth->trunks[static_cast<std::size_t>(missedRows[k])];
    const double bearing = std::atan2(t.y, t.x) * 180 / M_PI;
    const int row = detectionCount() + static_cast<int>(k);
    put(row, DetectionStatus::MissedTruth,
        {std::hypot(t.x, t.y), bearing, t.x, t.y, t.diameter > 0 ? t.diameter : std::nan(""), std::nan("")});
    item(row, 1)->setData(Qt::UserRole, missedRows[k]);  // which truth the row is
  }
  filter_->apply();
  syncing_ = true;
  highlightDetection(selected);  // a re-score keeps the user's row
  syncing_ = false;
}

void DetectionTable::highlightDetection(int index) {
  syncing_ = true;
  // Through the selection model: QAbstractItemView::selectRow() depends on
  // focus and current-index state that a hidden or unfocused view lacks.
  if (index >= 0 && index < detectionCount())
    selectionModel()->select(model()->index(index, 0),
                             QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  else
    clearSelection();
  syncing_ = false;
}

int DetectionTable::highlightedDetection() const {
  const auto rows = selectionModel() ? selectionModel()->selectedRows() : QModelIndexList{};
  const int row = rows.isEmpty() ? -1 : rows.front().row();
  return row < detectionCount() ? row : -1;
}

}  // namespace orchard::gui
