#include "trunks/metrics_panel.h"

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
enum ErrorRole { kX = Qt::UserRole + 10, kY, kMissed, kIndex };

const QString kNoValue = QStringLiteral("–");

// The band names the core uses by default, for an empty table before any
// evaluation arrives (taken from the core, not spelled again here).
std::vector<std::string> defaultBandNames() {
  std::vector<std::string> names;
  for (const auto& b : orchard::evaluateTrunks({}, orchard::FrameTruth{}).bands) names.push_back(b.name);
  return names;
}

const orchard::BandCounts* findBand(const std::optional<orchard::TrunkEvaluation>& e,
                                    const std::string& name) {
  if (!e) return nullptr;
  for (const auto& b : e->bands)
    if (b.name == name) return &b;
  return nullptr;
}

QString percent(double v) {
  return std::isfinite(v) ? QString::number(100.0 * v, 'f', 1) + QStringLiteral(" %") : QStringLiteral("N/A");
}

// Compared at the shown precision, so "=" is what the user reads as equal.
long long shown(double v) { return std::llround(v * 1000.0); }

MetricsPanel::Trend compare(double current, double previous, bool higherIsBetter) {
  if (!std::isfinite(current) || !std::isfinite(previous)) return MetricsPanel::Trend::None;
  const long long c = shown(current), p = shown(previous);
  if (c == p) return MetricsPanel::Trend::Same;
  return (c > p) == higherIsBetter ? MetricsPanel::Trend::Better : MetricsPanel::Trend::Worse;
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

QString positionErrorText(const orchard::BandCounts& b) {
  const double mean = b.errorMean(), sd = b.errorStd();
  if (!std::isfinite(mean)) return QStringLiteral("N/A");
  QString s = QString::number(mean, 'f', 3);
  if (std::isfinite(sd)) s += QStringLiteral(" ± ") + QString::number(sd, 'f', 3);
  return s + QStringLiteral(" m");
}

QString ratioText(int num, int den) { return QStringLiteral("%1 / %2").arg(num).arg(den); }

QTableWidgetItem* cell(const QString& text, MetricsPanel::Trend trend, const QString& tip) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsEnabled);
  item->setData(kTrendRole, static_cast<int>(trend));
  item->setForeground(colour(trend));
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  if (!tip.isEmpty()) item->setToolTip(tip);
  return item;
}

}  // namespace

MetricsPanel::MetricsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  const QStringList headers{tr("Precision"), tr("Recall"), tr("Matched / truths"), tr("TP / detections"),
                            tr("Position error")};
  for (Part& part : parts_) {
    part.title = new QLabel(this);
    part.title->setWordWrap(true);
    part.table = new QTableWidget(0, static_cast<int>(headers.size()), this);
    part.table->setHorizontalHeaderLabels(headers);
    part.table->horizontalHeaderItem(0)->setToolTip(
        tr("value, ▲ better / ▼ worse / = same as the previous "
           "parameter set, (previous value)"));
    part.table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    part.table->setSelectionMode(QAbstractItemView::NoSelection);
    part.table->setFocusPolicy(Qt::NoFocus);
    part.table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    part.table->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    // As tall as its four rows: the error list below gets the rest.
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

void MetricsPanel::setFrameEvaluation(std::optional<orchard::TrunkEvaluation> evaluation) {
  Part& part = parts_[index(Section::Frame)];
  part.summary = evaluation ? tr("Current frame") : tr("Current frame: no ground truth");
  part.current = std::move(evaluation);
  if (!part.current) clearFrameErrors();
  render(part);
}

void MetricsPanel::setDatasetEvaluation(std::optional<orchard::TrunkEvaluation> evaluation,
                                        int annotatedFrames, int frames) {
  Part& part = parts_[index(Section::Dataset)];
  part.summary = annotatedFrames > 0
                     ? tr("Dataset: %1 of %2 frames annotated").arg(annotatedFrames).arg(frames)
                     : tr("Dataset: none of %1 frames annotated").arg(frames);
  part.current = std::move(evaluation);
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
  std::vector<std::string> names;
  const auto& layoutOf = part.current ? part.current : part.previous;
  if (layoutOf && !layoutOf->bands.empty())
    for (const auto& b : layoutOf->bands) names.push_back(b.name);
  else
    names = defaultBandNames();

  QTableWidget* t = part.table;
  t->setRowCount(static_cast<int>(names.size()));
  QStringList rowNames;
  for (const auto& n : names) rowNames << QString::fromStdString(n);
  t->setVerticalHeaderLabels(rowNames);
  for (int row = 0; row < static_cast<int>(names.size()); ++row) {
    const std::string& name = names[static_cast<std::size_t>(row)];
    const orchard::BandCounts* cur = findBand(part.current, name);
    const orchard::BandCounts* prev = findBand(part.previous, name);
    const auto rate = [&](Column col, double (orchard::BandCounts::*get)() const) {
      const double c = cur ? (cur->*get)() : NAN, p = prev ? (prev->*get)() : NAN;
      const Trend trend = cur && prev ? compare(c, p, true) : Trend::None;
      QString text = cur ? percent(c) : kNoValue;
      text += mark(trend);
      if (prev) text += QStringLiteral(" (%1)").arg(percent(p));
      t->setItem(row, static_cast<int>(col), cell(text, trend, {}));
    };
    rate(Column::Precision, &orchard::BandCounts::precision);
    rate(Column::Recall, &orchard::BandCounts::recall);
    const auto counts = [&](Column col, int curNum, int curDen, int prevNum, int prevDen) {
      QString text = cur ? ratioText(curNum, curDen) : kNoValue;
      if (prev && (!cur || curNum != prevNum || curDen != prevDen))
        text += QStringLiteral(" (%1)").arg(ratioText(prevNum, prevDen));
      t->setItem(row, static_cast<int>(col), cell(text, Trend::None, {}));
    };
    counts(Column::Truths, cur ? cur->matchedTruths : 0, cur ? cur->truths : 0,
           prev ? prev->matchedTruths : 0, prev ? prev->truths : 0);
    counts(Column::Detections, cur ? cur->truePositives : 0, cur ? cur->detections : 0,
           prev ? prev->truePositives : 0, prev ? prev->detections : 0);
    // Each band's true positives (banded by the detection's range), like the counts.
    const Trend trend = cur && prev ? compare(cur->errorMean(), prev->errorMean(), false) : Trend::None;
    QString text = cur ? positionErrorText(*cur) : kNoValue;
    text += mark(trend);
    if (prev) text += QStringLiteral(" (%1)").arg(positionErrorText(*prev));
    t->setItem(row, static_cast<int>(Column::PositionError),
               cell(text, trend, tr("mean ± standard deviation of the matched distances; lower is better")));
  }
}

void MetricsPanel::setFrameErrors(const orchard::TrunkEvaluation& evaluation,
                                  const std::vector<orchard::DetectedTrunk>& detections,
                                  const orchard::FrameTruth& truth) {
  clearFrameErrors();
  const auto add = [this](const QString& what, double x, double y, bool missed, int idx) {
    auto* item = new QListWidgetItem(QStringLiteral("%1 at x=%2, y=%3, %4 m")
                                         .arg(what)
                                         .arg(x, 0, 'f', 2)
                                         .arg(y, 0, 'f', 2)
                                         .arg(std::hypot(x, y), 0, 'f', 1),
                                     errors_);
    item->setData(kX, x);
    item->setData(kY, y);
    item->setData(kMissed, missed);
    item->setData(kIndex, idx);
    item->setForeground(missed ? QColor(0x1f, 0x5f, 0xbf) : QColor(0xc6, 0x28, 0x28));
  };
  // Nearest first: near-range errors are the ones Table II weighs most.
  const auto byRange = [](std::vector<std::pair<double, int>>& v) { std::sort(v.begin(), v.end()); };
  std::vector<std::pair<double, int>> missed, fps;
  for (int i : evaluation.missed)
    if (i >= 0 && i < static_cast<int>(truth.trunks.size())) {
      const auto& t = truth.trunks[static_cast<std::size_t>(i)];
      missed.emplace_back(std::hypot(t.x, t.y), i);
    }
  for (int i : evaluation.falsePositives)
    if (i >= 0 && i < static_cast<int>(detections.size())) {
      const auto& d = detections[static_cast<std::size_t>(i)];
      fps.emplace_back(std::hypot(d.x, d.y), i);
    }
  byRange(missed);
  byRange(fps);
  for (const auto& [r, i] : missed) {
    const auto& t = truth.trunks[static_cast<std::size_t>(i)];
    add(tr("missed trunk"), t.x, t.y, true, i);
  }
  for (const auto& [r, i] : fps) {
    const auto& d = detections[static_cast<std::size_t>(i)];
    add(tr("false positive"), d.x, d.y, false, i);
  }
  errorsTitle_->setText(
      errors_->count()
          ? tr("Errors in this frame: %1 missed, %2 false (click to show)").arg(missed.size()).arg(fps.size())
          : tr("No errors in this frame"));
}

void MetricsPanel::clearFrameErrors() {
  errors_->clear();
  errorsTitle_->setText(tr("Errors in this frame (click to show)"));
}

void MetricsPanel::onErrorClicked(QListWidgetItem* item) {
  if (!item) return;
  emit jumpTo(item->data(kX).toDouble(), item->data(kY).toDouble(), item->data(kMissed).toBool(),
              item->data(kIndex).toInt());
}

int MetricsPanel::bandCount(Section section) const { return table(section)->rowCount(); }

QString MetricsPanel::bandName(Section section, int band) const {
  const auto* item = table(section)->verticalHeaderItem(band);
  return item ? item->text() : QString();
}

QString MetricsPanel::cellText(Section section, int band, Column column) const {
  const auto* item = table(section)->item(band, static_cast<int>(column));
  return item ? item->text() : QString();
}

MetricsPanel::Trend MetricsPanel::trend(Section section, int band, Column column) const {
  const auto* item = table(section)->item(band, static_cast<int>(column));
  return item ? static_cast<Trend>(item->data(kTrendRole).toInt()) : Trend::None;
}

QString MetricsPanel::summaryText(Section section) const { return parts_[index(section)].summary; }

int MetricsPanel::errorCount() const { return errors_->count(); }

QString MetricsPanel::errorText(int row) const {
  const auto* item = errors_->item(row);
  return item ? item->text() : QString();
}

}  // namespace orchard::gui
