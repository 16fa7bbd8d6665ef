#include "common/detection_status.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>
#include <array>

namespace orchard::gui {

QString statusText(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::Rejected: return QObject::tr("rejected");
    case DetectionStatus::Accepted: return QObject::tr("accepted");
    case DetectionStatus::Matched: return QObject::tr("matched");
    case DetectionStatus::FalsePositive: return QObject::tr("false positive");
    case DetectionStatus::DontCare: return QObject::tr("don't care");
    case DetectionStatus::MissedTruth: return QObject::tr("missed truth");
  }
  return {};
}

QString statusHelp(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::Rejected: return QObject::tr("a candidate the pipeline rejected; not scored");
    case DetectionStatus::Accepted: return QObject::tr("a detection; the frame has no ground truth to score it");
    case DetectionStatus::Matched: return QObject::tr("a detection matched to a ground-truth object (true positive)");
    case DetectionStatus::FalsePositive: return QObject::tr("a detection no ground-truth object matches");
    case DetectionStatus::DontCare:
      return QObject::tr("matched to a ground-truth object marked not visible: in neither count");
    case DetectionStatus::MissedTruth: return QObject::tr("a ground-truth object no detection matches (false negative)");
  }
  return {};
}

// The views' colours: accepted green, rejected red, truth blue; errors stand out.
QColor statusColour(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::Rejected: return {150, 150, 150};
    case DetectionStatus::Accepted: return {20, 140, 20};
    case DetectionStatus::Matched: return {20, 140, 20};
    case DetectionStatus::FalsePositive: return {200, 40, 40};
    case DetectionStatus::DontCare: return {120, 120, 160};
    case DetectionStatus::MissedTruth: return {40, 100, 230};
  }
  return {};
}

QTableWidgetItem* statusItem(DetectionStatus s) {
  auto* item = new QTableWidgetItem(statusText(s));
  item->setData(Qt::UserRole, static_cast<int>(s));
  item->setForeground(statusColour(s));
  item->setToolTip(statusHelp(s));
  if (s == DetectionStatus::FalsePositive || s == DetectionStatus::MissedTruth) {
    QFont f = item->font();
    f.setBold(true);
    item->setFont(f);
  }
  return item;
}

std::optional<DetectionStatus> statusOf(const QTableWidget& table, int row, int column) {
  const QTableWidgetItem* item = table.item(row, column);
  if (!item) return std::nullopt;
  bool ok = false;
  const int v = item->data(Qt::UserRole).toInt(&ok);
  if (!ok || v < 0 || v > static_cast<int>(DetectionStatus::MissedTruth)) return std::nullopt;
  return static_cast<DetectionStatus>(v);
}

namespace {
QString showName(StatusFilter::Show s) {
  switch (s) {
    case StatusFilter::All: return QObject::tr("All rows");
    case StatusFilter::Kept: return QObject::tr("Detections");
    case StatusFilter::RejectedOnly: return QObject::tr("Rejected candidates");
    case StatusFilter::MatchedOnly: return QObject::tr("Matched");
    case StatusFilter::FalsePositives: return QObject::tr("False positives");
    case StatusFilter::Missed: return QObject::tr("Missed truth");
    case StatusFilter::Errors: return QObject::tr("Errors (false positives and misses)");
    case StatusFilter::ShowCount: break;
  }
  return {};
}
}  // namespace

StatusFilter::StatusFilter(QTableWidget* table, int statusColumn, QWidget* parent)
    : QComboBox(parent), table_(table), column_(statusColumn) {
  setObjectName("statusFilter");
  for (int s = 0; s < ShowCount; ++s) addItem(showName(static_cast<Show>(s)));
  setToolTip(tr("Which rows to list, by their status"));
  setSizeAdjustPolicy(QComboBox::AdjustToContents);
  connect(this, &QComboBox::currentIndexChanged, this, [this] { apply(); });
}

void StatusFilter::setShow(Show show) { setCurrentIndex(show); }

bool StatusFilter::shows(Show show, DetectionStatus s) {
  using S = DetectionStatus;
  switch (show) {
    case All: return true;
    case Kept: return s == S::Accepted || s == S::Matched || s == S::FalsePositive || s == S::DontCare;
    case RejectedOnly: return s == S::Rejected;
    case MatchedOnly: return s == S::Matched;
    case FalsePositives: return s == S::FalsePositive;
    case Missed: return s == S::MissedTruth;
    case Errors: return s == S::FalsePositive || s == S::MissedTruth;
    case ShowCount: break;
  }
  return true;
}

void StatusFilter::apply() {
  std::array<int, ShowCount> counts{};
  const Show current = show();
  for (int row = 0; row < table_->rowCount(); ++row) {
    const std::optional<DetectionStatus> s = statusOf(*table_, row, column_);
    for (int k = 0; k < ShowCount; ++k) counts[static_cast<std::size_t>(k)] += !s || shows(static_cast<Show>(k), *s);
    table_->setRowHidden(row, s && !shows(current, *s));
  }
  for (int k = 0; k < ShowCount; ++k)
    setItemText(k, QStringLiteral("%1 (%2)").arg(showName(static_cast<Show>(k))).arg(counts[static_cast<std::size_t>(k)]));
}

int StatusFilter::shownRows() const {
  int n = 0;
  for (int row = 0; row < table_->rowCount(); ++row) n += !table_->isRowHidden(row);
  return n;
}

QWidget* tableWithFilter(QTableWidget* table, StatusFilter* filter) {
  auto* page = new QWidget;
  auto* column = new QVBoxLayout(page);
  column->setContentsMargins(0, 2, 0, 0);
  column->setSpacing(2);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(4, 0, 4, 0);
  bar->addWidget(new QLabel(QObject::tr("Show:")));
  bar->addWidget(filter);
  bar->addStretch(1);
  column->addLayout(bar);
  column->addWidget(table, 1);
  return page;
}

}  // namespace orchard::gui
