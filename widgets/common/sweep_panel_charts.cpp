// The sweep panel's charts: the pipeline's trade-off curve and its rates
// against the swept value, drawn from the points' figures (MetricList), and
// saved as PNG for reports.
#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QDir>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "common/sweep_panel.h"

namespace orchard::gui {

namespace {

QChart* emptyChart(const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  return chart;
}

QValueAxis* axis(QChart* chart, Qt::Alignment where, const QString& title, double lo, double hi) {
  auto* a = new QValueAxis;
  a->setTitleText(title);
  a->setRange(lo, hi);
  chart->addAxis(a, where);
  return a;
}

void attach(QChart* chart, QAbstractSeries* s, QValueAxis* x, QValueAxis* y) {
  chart->addSeries(s);
  s->attachAxis(x);
  s->attachAxis(y);
}

QLineSeries* line(const QString& name) {
  auto* s = new QLineSeries;
  s->setName(name);
  s->setPointsVisible(true);
  return s;
}

QScatterSeries* bestMarker(const QString& name) {
  auto* s = new QScatterSeries;
  s->setName(name);
  s->setMarkerSize(14);
  s->setColor(QColor(0xe0, 0x8a, 0x00));
  return s;
}

}  // namespace

// The points' figures, each as the pipeline lists them.
std::vector<orchard::MetricList> SweepPanel::pointMetrics() const {
  std::vector<orchard::MetricList> out;
  for (const auto& p : points_) out.push_back(p.evaluation.has_value() ? pipeline_.metrics(p.evaluation) : orchard::MetricList{});
  return out;
}

QString SweepPanel::metricLabel(const orchard::PipelineInterface::MetricRef& ref) const {
  for (const auto& list : pointMetrics())
    for (const auto& m : list)
      if (m.group == ref.first && m.key == ref.second) return QString::fromStdString(m.label);
  return QString::fromStdString(ref.second);
}

QString SweepPanel::tradeOffTitle() const {
  const auto [x, y] = pipeline_.tradeOff();
  return tr("%1–%2").arg(metricLabel(y), metricLabel(x));
}

QChart* SweepPanel::makePrChart() const {
  if (points_.empty()) return emptyChart(tradeOffTitle());
  const auto [xRef, yRef] = pipeline_.tradeOff();
  auto* chart = emptyChart(tr("%1 over %2").arg(tradeOffTitle(), labelOf(sweptKey_)));
  auto* x = axis(chart, Qt::AlignBottom, tr("%1 (%)").arg(metricLabel(xRef)), 0, 100);
  auto* y = axis(chart, Qt::AlignLeft, tr("%1 (%)").arg(metricLabel(yRef)), 0, 100);
  const auto metrics = pointMetrics();
  // The trade-off of the whole (the pipeline's group) and of its first group
  // (trunks: the nearest band) when that is another.
  std::vector<std::string> groups{yRef.first};
  for (const auto& list : metrics)
    if (!list.empty() && list.front().group != yRef.first && groups.size() == 1) groups.push_back(list.front().group);
  std::vector<QXYSeries*> series;
  for (const auto& g : groups) series.push_back(line(QString::fromStdString(g)));
  auto* best = bestMarker(tr("best"));
  for (std::size_t i = 0; i < metrics.size(); ++i)
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      // Undefined rates (no detection, no truth) have no place on the plot.
      const double vx = orchard::metricValue(metrics[i], groups[gi], xRef.second);
      const double vy = orchard::metricValue(metrics[i], groups[gi], yRef.second);
      if (!std::isfinite(vx) || !std::isfinite(vy)) continue;
      series[gi]->append(100 * vx, 100 * vy);
      if (gi == 0 && static_cast<int>(i) == best_) best->append(100 * vx, 100 * vy);
    }
  for (QXYSeries* s : series) attach(chart, s, x, y);
  attach(chart, best, x, y);
  return chart;
}

QChart* SweepPanel::makeMetricChart() const {
  if (points_.empty()) return emptyChart(tr("Metrics versus parameter"));
  const auto score = pipeline_.sweepScore();
  const std::string group = pipeline_.tradeOff().second.first;
  const auto metrics = pointMetrics();
  // Every rate of the pipeline's group, against the swept value.
  std::vector<std::pair<std::string, std::string>> rates;  // key, label
  for (const auto& list : metrics)
    for (const auto& m : list)
      if (m.group == group && m.percent &&
          std::none_of(rates.begin(), rates.end(), [&m](const auto& r) { return r.first == m.key; }))
        rates.emplace_back(m.key, m.label);
  QStringList names;
  for (const auto& r : rates) names << QString::fromStdString(r.second);
  auto* chart = emptyChart(tr("%1 %2 versus %3").arg(QString::fromStdString(group), names.join(", "), labelOf(sweptKey_)));
  double lo = points_.front().value, hi = points_.back().value;
  if (!(hi > lo)) {  // one value: give the axis some width
    lo -= 1;
    hi += 1;
  }
  auto* x = axis(chart, Qt::AlignBottom, labelOf(sweptKey_), lo, hi);
  auto* y = axis(chart, Qt::AlignLeft, tr("%"), 0, 100);
  std::vector<QXYSeries*> series;
  for (const auto& r : rates) series.push_back(line(QString::fromStdString(r.first)));
  auto* best = bestMarker(tr("best %1").arg(metricLabel(score)));
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const double v = points_[i].value;
    for (std::size_t r = 0; r < rates.size(); ++r) {
      const double m = orchard::metricValue(metrics[i], group, rates[r].first);
      if (std::isfinite(m)) series[r]->append(v, 100 * m);
    }
    const double s = orchard::metricValue(metrics[i], score.first, score.second);
    if (static_cast<int>(i) == best_ && std::isfinite(s)) best->append(v, 100 * s);
  }
  for (QXYSeries* s : series) attach(chart, s, x, y);
  attach(chart, best, x, y);
  return chart;
}

QStringList SweepPanel::saveCharts(const QString& dir, const QString& prefix) {
  if (points_.empty() || !QDir().mkpath(dir)) return {};
  // Fresh views at a fixed size, so the files do not depend on how large the
  // panel happens to be (or whether it is shown at all).
  const QString stem =
      QDir(dir).filePath((prefix.isEmpty() ? QString() : prefix + "_") + QStringLiteral("sweep_%1").arg(sweptKey_));
  const std::pair<QString, QChart*> charts[] = {{stem + QStringLiteral("_pr.png"), makePrChart()},
                                                {stem + QStringLiteral("_metrics.png"), makeMetricChart()}};
  QStringList written;
  bool ok = true;
  for (const auto& [path, chart] : charts) {
    QChartView view(chart);  // owns the chart
    view.setRenderHint(QPainter::Antialiasing);
    view.setAttribute(Qt::WA_DontShowOnScreen);
    view.resize(900, 560);
    view.show();
    // The chart lays itself out on posted layout requests.
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    const QImage image = view.grab().toImage();
    if (ok && image.save(path, "PNG"))
      written << path;
    else
      ok = false;
  }
  return ok ? written : QStringList{};
}

}  // namespace orchard::gui
