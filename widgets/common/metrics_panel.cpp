#include "common/metrics_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace orchard::gui {

namespace {

constexpr int kTrendRole = Qt::UserRole + 1;
constexpr int kErrorRole = Qt::UserRole + 10;
const QString kNoValue = QStringLiteral("–");
using orchard::Metric;

const Metric* findMetric(const std::optional<orchard::MetricList>& list, const std::string& group, const std::string& key) {
  if (!list) return nullptr;
  for (const Metric& m : *list)
    if (m.group == group && m.key == key) return &m;
  return nullptr;
}

QString valueText(const Metric& m) {
  if (!m.text.empty()) return QString::fromStdString(m.text);
  if (!std::isfinite(m.value)) return QStringLiteral("N/A");
  if (m.percent) return QString::number(100.0 * m.value, 'f', 1) + QStringLiteral(" %");
  return QString::number(m.value, 'g', 4);
}

// Compared at the shown precision, so "=" is what the user reads as equal.
long long shown(double v) { return std::llround(v * 1000.0); }

MetricsPanel::Trend compare(const Metric& current, const Metric& previous) {
  if (current.better == Metric::Better::Neither) return MetricsPanel::Trend::None;
  if (!std::isfinite(current.value) || !std::isfinite(previous.value)) return MetricsPanel::Trend::None;
  const long long c = shown(current.value), p = shown(previous.value);
  if (c == p) return MetricsPanel::Trend::Same;
  return (c > p) == (current.better == Metric::Better::Higher) ? MetricsPanel::Trend::Better
                                                               : MetricsPanel::Trend::Worse;
}

QString mark(MetricsPanel::Trend t) {
  switch (t) {
    case MetricsPanel::Trend::Better:
      return QStringLiteral(" ▲");
    case MetricsPanel::Trend::Worse:
      return QStringLiteral(" ▼");
    case MetricsPanel::Trend::Same:
      return QStringLiteral(" =");
    case MetricsPanel::Trend::None:
      break;
  }
  return {};
}

QColor colour(MetricsPanel::Trend t) {
  switch (t) {
    case MetricsPanel::Trend::Better:
      return QColor(0x1b, 0x7f, 0x37);
    case MetricsPanel::Trend::Worse:
      return QColor(0xc6, 0x28, 0x28);
    default:
      return QColor(0x60, 0x60, 0x60);
  }
}

QTableWidgetItem* cell(const QString& text, MetricsPanel::Trend trend) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsEnabled);
  item->setData(kTrendRole, static_cast<int>(trend));
  item->setForeground(colour(trend));
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

MetricsPanel::MetricsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  for (Part& part : parts_) {
    part.title = new QLabel(this);
    part.title->setWordWrap(true);
    part.table = new QTableWidget(0, 0, this);
    part.table->setToolTip(tr("value, ▲ better / ▼ worse / = same as the previous parameter set, (previous value)"));
    part.table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    part.table->setSelectionMode(QAbstractItemView::NoSelection);
    part.table->setFocusPolicy(Qt::NoFocus);
    part.table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    part.table->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    // As tall as its rows: the error list below gets the rest.
    part.table->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
    part.table->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    part.table->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    part.table->horizontalHeader()->setStretchLastSection(true);
    layout->addWidget(part.title);
    layout->addWidget(part.table);
  }
  errorsTitle_ = new QLabel(tr("Errors in this frame (click to show)"), this);
  errors_ = new QListWidget(this);
  layout->addWidget(errorsTitle_);
  layout->addWidget(errors_, 1);
  connect(errors_, &QListWidget::itemClicked, this, &MetricsPanel::onErrorClicked);

  parts_[index(Section::Frame)].summary = tr("Current frame: no ground truth");
  parts_[index(Section::Dataset)].summary = tr("Dataset: no annotated frame");
  for (Part& part : parts_) render(part);
}

void MetricsPanel::setFrameMetrics(std::optional<orchard::MetricList> metrics) {
  Part& part = parts_[index(Section::Frame)];
  part.summary = metrics ? tr("Current frame") : tr("Current frame: no ground truth");
  part.current = std::move(metrics);
  if (!part.current) clearFrameErrors();
  render(part);
}

void MetricsPanel::setDatasetMetrics(std::optional<orchard::MetricList> metrics, int annotatedFrames, int frames) {
  Part& part = parts_[index(Section::Dataset)];
  part.summary = annotatedFrames > 0 ? tr("Dataset: %1 of %2 frames annotated").arg(annotatedFrames).arg(frames)
                                     : tr("Dataset: none of %1 frames annotated").arg(frames);
  part.current = std::move(metrics);
  render(part);
}

void MetricsPanel::parametersChanged() {
  // Idempotent: several changes before the next result (a drag) keep the
  // same baseline. Nothing shown (no truth) means no baseline, not an old one.
  for (Part& part : parts_) part.previous = part.current;
}

void MetricsPanel::resetFrameBaseline() {
  Part& part = parts_[index(Section::Frame)];
  part.previous.reset();
  render(part);
}

void MetricsPanel::render(Part& part) {
  part.title->setText(QStringLiteral("<b>%1</b>").arg(part.summary.toHtmlEscaped()));
  // Rows and columns in the order the pipeline lists its figures.
  std::vector<std::string> groups;
  std::vector<std::pair<std::string, std::string>> columns;  // key, label
  if (part.current || part.previous) part.layout = part.current ? part.current : part.previous;
  const auto& layoutOf = part.layout;
  if (layoutOf)
    for (const Metric& m : *layoutOf) {
      if (std::find(groups.begin(), groups.end(), m.group) == groups.end()) groups.push_back(m.group);
      if (std::none_of(columns.begin(), columns.end(), [&m](const auto& c) { return c.first == m.key; }))
        columns.emplace_back(m.key, m.label);
    }
  QTableWidget* t = part.table;
  t->clear();
  t->setRowCount(static_cast<int>(groups.size()));
  t->setColumnCount(static_cast<int>(columns.size()));
  QStringList rowNames, headers;
  for (const auto& g : groups) rowNames << QString::fromStdString(g);
  part.keys.clear();
  for (const auto& [key, label] : columns) {
    headers << QString::fromStdString(label);
    part.keys.push_back(key);
  }
  t->setVerticalHeaderLabels(rowNames);
  t->setHorizontalHeaderLabels(headers);
  for (int row = 0; row < static_cast<int>(groups.size()); ++row)
    for (int col = 0; col < static_cast<int>(columns.size()); ++col) {
      const std::string& g = groups[static_cast<std::size_t>(row)];
      const std::string& k = columns[static_cast<std::size_t>(col)].first;
      const Metric* cur = findMetric(part.current, g, k);
      const Metric* prev = findMetric(part.previous, g, k);
      const Trend trend = cur && prev ? compare(*cur, *prev) : Trend::None;
      QString text = cur ? valueText(*cur) : kNoValue;
      text += mark(trend);
      // A count is shown with its previous value only when that differs.
      if (prev && !(cur && cur->better == Metric::Better::Neither && valueText(*cur) == valueText(*prev)))
        text += QStringLiteral(" (%1)").arg(valueText(*prev));
      t->setItem(row, col, cell(text, trend));
    }
}

void MetricsPanel::setFrameErrors(std::vector<ErrorItem> errors) {
  clearFrameErrors();
  // In the pipeline's order (e.g. nearest first: near-range errors are the
  // ones Table II weighs most), misses before false detections.
  std::stable_sort(errors.begin(), errors.end(), [](const ErrorItem& a, const ErrorItem& b) {
    return a.missed != b.missed ? a.missed : a.order < b.order;
  });
  errorItems_ = std::move(errors);
  int missed = 0;
  for (std::size_t i = 0; i < errorItems_.size(); ++i) {
    const ErrorItem& e = errorItems_[i];
    missed += e.missed;
    auto* item = new QListWidgetItem(e.what, errors_);
    item->setData(kErrorRole, static_cast<int>(i));
    item->setForeground(e.missed ? QColor(0x1f, 0x5f, 0xbf) : QColor(0xc6, 0x28, 0x28));
  }
  const int falses = static_cast<int>(errorItems_.size()) - missed;
  errorsTitle_->setText(errors_->count()
                            ? tr("Errors in this frame: %1 missed, %2 false (click to show)").arg(missed).arg(falses)
                            : tr("No errors in this frame"));
}

void MetricsPanel::clearFrameErrors() {
  errors_->clear();
  errorItems_.clear();
  errorsTitle_->setText(tr("Errors in this frame (click to show)"));
}

void MetricsPanel::onErrorClicked(QListWidgetItem* item) {
  if (!item) return;
  const int i = item->data(kErrorRole).toInt();
  if (i >= 0 && i < static_cast<int>(errorItems_.size())) emit jumpTo(errorItems_[static_cast<std::size_t>(i)]);
}

int MetricsPanel::rowCount(Section section) const { return table(section)->rowCount(); }

QString MetricsPanel::rowName(Section section, int row) const {
  const auto* item = table(section)->verticalHeaderItem(row);
  return item ? item->text() : QString();
}

int MetricsPanel::columnOf(Section section, const QString& key) const {
  const auto& keys = parts_[index(section)].keys;
  const auto it = std::find(keys.begin(), keys.end(), key.toStdString());
  return it == keys.end() ? -1 : static_cast<int>(it - keys.begin());
}

QString MetricsPanel::cellText(Section section, int row, const QString& key) const {
  const int col = columnOf(section, key);
  const auto* item = col < 0 ? nullptr : table(section)->item(row, col);
  return item ? item->text() : QString();
}

MetricsPanel::Trend MetricsPanel::trend(Section section, int row, const QString& key) const {
  const int col = columnOf(section, key);
  const auto* item = col < 0 ? nullptr : table(section)->item(row, col);
  return item ? static_cast<Trend>(item->data(kTrendRole).toInt()) : Trend::None;
}

QString MetricsPanel::summaryText(Section section) const { return parts_[index(section)].summary; }

int MetricsPanel::errorCount() const { return errors_->count(); }

QString MetricsPanel::errorText(int row) const {
  const auto* item = errors_->item(row);
  return item ? item->text() : QString();
}

}  // namespace orchard::gui
