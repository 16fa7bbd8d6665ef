#include "common/sweep_panel.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "framework/errors.h"

namespace orchard::gui {

namespace {

bool numeric(const orchard::ParamSpec& s) {
  return s.type == orchard::ParamType::Int || s.type == orchard::ParamType::Real;
}

int decimalsOf(const orchard::ParamSpec& s) {
  if (s.type == orchard::ParamType::Int) return 0;
  int d = 0;
  for (double step = s.step; d < 6 && std::abs(step - std::round(step)) > 1e-9; step *= 10) ++d;
  return std::max(d, 1);
}

double specStep(const orchard::ParamSpec& s) {
  return s.type == orchard::ParamType::Int ? std::max(1.0, s.step) : s.step;
}

// About ten values over the spec's range, on the spec's step grid: a first
// look at the whole range the user then narrows.
double defaultStep(const orchard::ParamSpec& s) {
  const double unit = specStep(s), span = s.maxValue - s.minValue;
  if (!(span > 0)) return unit;
  return std::max(unit, std::ceil(span / 10.0 / unit) * unit);
}

}  // namespace

void SweepWorker::run(quint64 generation, const Job& job, const orchard::CancelToken& cancel) {
  if (cancel.cancelled()) {
    emit cancelled(generation);
    return;
  }
  // A stage-6 sweep calls back thousands of times per second: forward a
  // change of at least 0.1 %, and the end, not every call.
  int lastPermille = -1;
  const orchard::SweepProgress progressFn = [&](int done, int total) {
    const int permille = total > 0 ? static_cast<int>(1000LL * done / total) : 1000;
    if (permille != lastPermille || done == total) {
      lastPermille = permille;
      emit progress(generation, done, total);
    }
  };
  try {
    auto points = orchard::sweepParameter(pipeline_, *job.frames, job.params, job.key, job.range, job.matchRadius,
                                          cancel, progressFn);
    emit done(generation, points);
  } catch (const orchard::Cancelled&) {
    emit cancelled(generation);
  } catch (const std::exception& e) {
    emit failed(generation, QString::fromStdString(e.what()));
  }
}

// ---------------------------------------------------------------------------

SweepPanel::SweepPanel(const orchard::PipelineInterface& pipeline, QWidget* parent)
    : QWidget(parent), pipeline_(pipeline), radius_(pipeline.defaultMatchRadius()) {
  qRegisterMetaType<std::vector<orchard::SweepPoint>>();
  keys_ = new QComboBox(this);
  from_ = new QDoubleSpinBox(this);
  to_ = new QDoubleSpinBox(this);
  step_ = new QDoubleSpinBox(this);
  run_ = new QPushButton(tr("Run sweep"), this);
  cancel_ = new QPushButton(tr("Cancel"), this);
  useBest_ = new QPushButton(tr("Use best value"), this);
  progress_ = new QProgressBar(this);
  status_ = new QLabel(tr("Pick a parameter and a range, then Run."), this);
  bestLabel_ = new QLabel(this);
  status_->setWordWrap(true);
  bestLabel_->setWordWrap(true);
  cancel_->setEnabled(false);
  useBest_->setEnabled(false);
  progress_->setRange(0, 1);
  progress_->setValue(0);

  auto* form = new QFormLayout;
  form->addRow(tr("Parameter"), keys_);
  auto* range = new QHBoxLayout;
  range->addWidget(new QLabel(tr("from"), this));
  range->addWidget(from_);
  range->addWidget(new QLabel(tr("to"), this));
  range->addWidget(to_);
  range->addWidget(new QLabel(tr("step"), this));
  range->addWidget(step_);
  form->addRow(tr("Range"), range);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(progress_, 1);

  prView_ = new QChartView(makePrChart(), this);  // empty until a sweep has points
  metricView_ = new QChartView(makeMetricChart(), this);
  for (QChartView* v : {prView_, metricView_}) {
    v->setRenderHint(QPainter::Antialiasing);
    v->setMinimumSize(260, 160);
  }
  auto* charts = new QSplitter(Qt::Horizontal, this);
  charts->addWidget(prView_);
  charts->addWidget(metricView_);

  auto* best = new QHBoxLayout;
  best->addWidget(bestLabel_, 1);
  best->addWidget(useBest_);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addLayout(buttons);
  layout->addWidget(status_);
  layout->addWidget(charts, 1);
  layout->addLayout(best);

  connect(keys_, &QComboBox::currentIndexChanged, this, &SweepPanel::onKeyChanged);
  connect(run_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &SweepPanel::cancel);
  connect(useBest_, &QPushButton::clicked, this, [this] {
    if (best_ >= 0 && best_ < static_cast<int>(points_.size()))
      emit applyValue(sweptKey_, points_[static_cast<std::size_t>(best_)].value);
  });

  worker_ = new SweepWorker(pipeline_);
  relay(worker_, &SweepWorker::done, &replies_, [this](quint64 g, const auto& points) { onDone(g, points); });
  relay(worker_, &SweepWorker::failed, &replies_, [this](quint64 g, const QString& m) { onFailed(g, m); });
  relay(worker_, &SweepWorker::cancelled, &replies_, [this](quint64 g) { onCancelled(g); });
  relay(worker_, &SweepWorker::progress, &replies_, [this](quint64 g, int d, int t) { onProgress(g, d, t); });
  thread_.adopt(worker_);
}

// thread_'s destructor then ends the thread and waits for it.
SweepPanel::~SweepPanel() { token_.cancel(); }  // sweepParameter notices between frames and at the stages' checks

void SweepPanel::setInputs(const orchard::FrameSet& frames) {
  frames_ = frames.clone();
  if (running_) {  // its points would belong to the old frames
    ++generation_;
    token_.cancel();
    setRunning(false);
    setStatus(tr("Sweep cancelled: the frames changed."));
    emit sweepCancelled();
  }
}

void SweepPanel::setParams(const orchard::ParamSet& params) {
  const QString current = key();
  params_ = params;
  QStringList keys;
  for (const auto& s : params_.specs())
    if (numeric(s)) keys << QString::fromStdString(s.key);
  QStringList shownKeys;
  for (int i = 0; i < keys_->count(); ++i) shownKeys << keys_->itemData(i).toString();
  if (keys == shownKeys) return;  // same pipeline: keep the user's key and range
  const QSignalBlocker block(keys_);
  keys_->clear();
  for (const QString& k : keys) keys_->addItem(labelOf(k), k);
  const int at = keys_->findData(current.isEmpty() ? QString::fromStdString(pipeline_.defaultSweepKey()) : current);
  keys_->setCurrentIndex(at >= 0 ? at : 0);
  onKeyChanged();
}

QString SweepPanel::labelOf(const QString& key) const {
  if (!params_.has(key.toStdString())) return key;
  const auto& s = params_.spec(key.toStdString());
  QString label = QString::fromStdString(s.label);
  if (!s.unit.empty()) label += QStringLiteral(" [%1]").arg(QString::fromStdString(s.unit));
  return label;
}

bool SweepPanel::setKey(const QString& key) {
  const int at = keys_->findData(key);
  if (at < 0) return false;
  if (at == keys_->currentIndex())
    onKeyChanged();  // still reset the range, as documented
  else
    keys_->setCurrentIndex(at);
  return true;
}

QString SweepPanel::key() const { return keys_->currentData().toString(); }

void SweepPanel::onKeyChanged() {
  const std::string k = key().toStdString();
  if (!params_.has(k)) return;
  const auto& s = params_.spec(k);
  for (QDoubleSpinBox* box : {from_, to_, step_}) {
    box->setDecimals(decimalsOf(s));  // before the range: it rounds to the decimals
    box->setSuffix(s.unit.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(s.unit));
  }
  from_->setRange(s.minValue, s.maxValue);
  to_->setRange(s.minValue, s.maxValue);
  step_->setRange(specStep(s), std::max(specStep(s), s.maxValue - s.minValue));
  for (QDoubleSpinBox* box : {from_, to_, step_}) box->setSingleStep(specStep(s));
  from_->setValue(s.minValue);
  to_->setValue(s.maxValue);
  step_->setValue(defaultStep(s));
  keys_->setToolTip(QString::fromStdString(s.help));
}

void SweepPanel::setRange(double from, double to, double step) {
  from_->setValue(from);  // the spin boxes clamp to the spec's range
  to_->setValue(to);
  step_->setValue(step);
}

double SweepPanel::from() const { return from_->value(); }
double SweepPanel::to() const { return to_->value(); }
double SweepPanel::step() const { return step_->value(); }

bool SweepPanel::start() {
  if (running_) return false;
  const QString k = key();
  if (k.isEmpty() || !params_.has(k.toStdString())) {
    setStatus(tr("No parameter to sweep: the panel has no parameter set."));
    return false;
  }
  if (!frames_ || frames_->size() == 0) {
    setStatus(tr("No frames to sweep over."));
    return false;
  }
  const double a = from(), b = to(), st = step();
  if (a > b) {
    setStatus(tr("'from' must not be above 'to'."));
    return false;
  }
  if ((b - a) / st > 10000) {
    setStatus(tr("More than 10,000 values: use a larger step."));
    return false;
  }
  SweepWorker::Job job{frames_, params_, k.toStdString(), orchard::SweepRange{a, b, st}, radius_};
  sweptFrames_ = 0;
  for (std::size_t i = 0; i < frames_->size(); ++i) sweptFrames_ += frames_->hasTruth(i);
  const int values = static_cast<int>(job.range.values().size());
  ++generation_;
  token_ = orchard::CancelToken();
  runningKey_ = k;
  setRunning(true);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  setStatus(tr("Sweeping %1 over %2 values…").arg(labelOf(k)).arg(values));
  emit sweepStarted();
  thread_.post([w = worker_, generation = generation_, job = std::move(job), token = token_] { w->run(generation, job, token); });
  return true;
}

void SweepPanel::cancel() {
  if (!running_) return;
  token_.cancel();
  setStatus(tr("Cancelling…"));
}

void SweepPanel::setRunning(bool on) {
  running_ = on;
  run_->setEnabled(!on);
  cancel_->setEnabled(on);
  keys_->setEnabled(!on);
  for (QDoubleSpinBox* box : {from_, to_, step_}) box->setEnabled(!on);
}

void SweepPanel::setStatus(const QString& text) { status_->setText(text); }
QString SweepPanel::statusText() const { return status_->text(); }

void SweepPanel::onProgress(quint64 generation, int done, int total) {
  if (generation != generation_ || !running_) return;
  progress_->setRange(0, std::max(1, total));
  progress_->setValue(done);
  emit progressChanged(done, total);
}

void SweepPanel::onDone(quint64 generation, const std::vector<orchard::SweepPoint>& points) {
  if (generation != generation_) return;  // superseded (the frames changed)
  setRunning(false);
  points_ = points;
  sweptKey_ = runningKey_;
  best_ = pipeline_.bestSweepPoint(points_);
  progress_->setValue(progress_->maximum());
  const int frames = sweptFrames_;
  setStatus(tr("Swept %1 over %2 values on %3 annotated frames.")
                .arg(labelOf(sweptKey_))
                .arg(points_.size())
                .arg(frames));
  replot();
  emit sweepFinished();
}

void SweepPanel::onFailed(quint64 generation, const QString& message) {
  if (generation != generation_) return;
  setRunning(false);
  setStatus(tr("Sweep failed: %1").arg(message));
  emit sweepFailed(message);
}

void SweepPanel::onCancelled(quint64 generation) {
  if (generation != generation_) return;
  setRunning(false);
  setStatus(tr("Sweep cancelled at %1 of %2 runs.").arg(progress_->value()).arg(progress_->maximum()));
  emit sweepCancelled();
}

void SweepPanel::replot() {
  // QChartView::setChart releases the old chart without deleting it.
  for (auto [view, chart] : {std::pair{prView_, makePrChart()}, std::pair{metricView_, makeMetricChart()}}) {
    QChart* old = view->chart();
    view->setChart(chart);
    delete old;
  }
  useBest_->setEnabled(best_ >= 0);
  if (best_ < 0) {
    bestLabel_->setText(tr("No value has a defined %1 (no detection or no truth).").arg(metricLabel(pipeline_.sweepScore())));
    return;
  }
  const auto& p = points_[static_cast<std::size_t>(best_)];
  const auto& spec = params_.spec(sweptKey_.toStdString());
  bestLabel_->setText(tr("Best %1 = %2: %3")
                          .arg(labelOf(sweptKey_), QString::fromStdString(spec.format(p.value)),
                               QString::fromStdString(pipeline_.bestSweepText(p))));
}

QString SweepPanel::csv() const {
  if (points_.empty()) return {};
  return QString::fromStdString(pipeline_.sweepCsv(sweptKey_.toStdString(), points_));
}

}  // namespace orchard::gui
