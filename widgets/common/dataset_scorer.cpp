#include "common/dataset_scorer.h"

#include <chrono>

#include "framework/errors.h"

namespace orchard::gui {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void DatasetScorerWorker::setInputs(std::shared_ptr<orchard::FrameSet> frames) {
  frames_ = std::move(frames);
  committed_ = false;
  frameErrors_.clear();
}

void DatasetScorerWorker::setTruth(int frameIndex, std::optional<orchard::FrameTruth> truth) {
  // The scorer checked the index against the inputs it last sent; inputs are
  // replaced only through this same queue, so it is still valid here.
  if (frames_ && frameIndex >= 0 && frameIndex < static_cast<int>(frames_->size()))
    frames_->setTruth(static_cast<std::size_t>(frameIndex), truth);
}

DatasetScore DatasetScorerWorker::score(quint64 generation) const {
  DatasetScore out;
  const std::size_t n = frames_ ? frames_->size() : 0;
  for (std::size_t i = 0; i < n; ++i) {
    // A frame whose run failed counts as not annotated, so a broken frame
    // cannot pass for one with every truth missed.
    std::optional<orchard::Evaluation> e;
    if (frameErrors_[i].isEmpty()) e = frames_->evaluate(i, radius_);
    if (e) {
      if (!out.total) out.total.emplace();
      pipeline_.accumulate(*out.total, *e);
      ++out.annotatedFrames;
    }
    out.perFrame.push_back(std::move(e));
  }
  out.generation = generation;
  out.params = params_;
  out.frameErrors = frameErrors_;
  return out;
}

void DatasetScorerWorker::run(quint64 generation, const orchard::ParamSet& params,
                              const orchard::CancelToken& cancel) {
  if (cancel.cancelled()) {  // superseded while queued: keep the caches as they are
    emit cancelled(generation);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int n = frames_ ? static_cast<int>(frames_->size()) : 0;
  std::vector<nlohmann::json> results(static_cast<std::size_t>(n));
  std::vector<QString> errors(static_cast<std::size_t>(n));
  committed_ = false;
  try {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      try {
        results[k] = frames_->run(k, params, 1, cancel);
      } catch (const orchard::Cancelled&) {
        throw;
      } catch (const std::exception& e) {
        // One unreadable frame must not hide the others' scores.
        errors[k] = QString::fromStdString(frames_->name(k) + ": " + e.what());
      }
      emit progress(generation, i + 1, n);
    }
    committed_ = true;
    params_ = params;
    frameErrors_ = std::move(errors);
    DatasetScore out = score(generation);
    out.results = std::move(results);
    out.ms = msSince(t0);
    emit done(generation, out);
  } catch (const orchard::Cancelled&) {
    emit cancelled(generation);
  } catch (const std::exception& e) {
    emit failed(generation, QString::fromStdString(e.what()));
  }
}

void DatasetScorerWorker::rescore(quint64 generation) {
  if (!committed_) {  // nothing complete yet: the next run will score the new truth
    emit cancelled(generation);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    DatasetScore out = score(generation);
    out.rescoredOnly = true;
    out.ms = msSince(t0);
    emit done(generation, out);
  } catch (const std::exception& e) {
    emit failed(generation, QString::fromStdString(e.what()));
  }
}

// ---------------------------------------------------------------------------

DatasetScorer::DatasetScorer(const orchard::PipelineInterface& pipeline, QObject* parent) : QObject(parent) {
  qRegisterMetaType<DatasetScore>();
  debounce_.setSingleShot(true);
  // A little longer than the runner's: the dataset run is the slower of the
  // two and should not start on every slider step the live view still shows.
  debounce_.setInterval(150);
  connect(&debounce_, &QTimer::timeout, this, &DatasetScorer::dispatch);

  worker_ = new DatasetScorerWorker(pipeline);
  relay(worker_, &DatasetScorerWorker::done, &replies_, [this](quint64 g, const DatasetScore& s) { onDone(g, s); });
  relay(worker_, &DatasetScorerWorker::failed, &replies_, [this](quint64 g, const QString& m) { onFailed(g, m); });
  relay(worker_, &DatasetScorerWorker::cancelled, &replies_, [this](quint64 g) { onCancelled(g); });
  relay(worker_, &DatasetScorerWorker::progress, &replies_, [this](quint64 g, int d, int t) { onProgress(g, d, t); });
  thread_.adopt(worker_);
}

// thread_'s destructor then ends the thread and waits for it.
DatasetScorer::~DatasetScorer() { cancel(); }

void DatasetScorer::supersede() {
  ++generation_;
  token_.cancel();
}

void DatasetScorer::setInputs(std::shared_ptr<orchard::FrameSet> inputs) {
  supersede();
  frameCount_ = inputs ? static_cast<int>(inputs->size()) : 0;
  last_.reset();
  thread_.post([w = worker_, inputs = std::move(inputs)]() mutable { w->setInputs(std::move(inputs)); });
}

void DatasetScorer::updateTruth(int frameIndex, std::optional<orchard::FrameTruth> truth) {
  if (frameIndex < 0 || frameIndex >= frameCount_) {
    emit failed(tr("no frame %1 to update the ground truth of (%2 frames)").arg(frameIndex).arg(frameCount_));
    return;
  }
  thread_.post([w = worker_, frameIndex, truth = std::move(truth)]() mutable { w->setTruth(frameIndex, std::move(truth)); });
  if (debounce_.isActive()) return;  // the pending run reads the new truth
  // A running run scores against the old truth: its result becomes stale, but
  // it is not cancelled, so it still commits the detections re-scored next.
  ++generation_;
  const quint64 generation = generation_;
  ++inFlight_;
  thread_.post([w = worker_, generation] { w->rescore(generation); });
}

void DatasetScorer::setMatchRadius(double radius) {
  thread_.post([w = worker_, radius] { w->setMatchRadius(radius); });
}

void DatasetScorer::requestScore(const orchard::ParamSet& params) {
  supersede();
  pending_ = params;
  debounce_.start();  // restarts: only the last request of a drag runs
}

void DatasetScorer::scoreNow(const orchard::ParamSet& params) {
  supersede();
  pending_ = params;
  debounce_.stop();
  dispatch();
}

void DatasetScorer::cancel() {
  supersede();
  debounce_.stop();
}

void DatasetScorer::dispatch() {
  token_ = orchard::CancelToken();  // the superseded run keeps its cancelled token
  const quint64 generation = generation_;
  ++runCount_;
  ++inFlight_;
  emit started(generation);
  thread_.post([w = worker_, generation, params = pending_, token = token_] { w->run(generation, params, token); });
}

void DatasetScorer::onDone(quint64 generation, const DatasetScore& score) {
  --inFlight_;
  if (generation != generation_) {
    ++discardedCount_;
    return;
  }
  ++scoredCount_;
  last_ = score;
  emit scored(score);
  QStringList errors;
  for (const QString& e : score.frameErrors)
    if (!e.isEmpty()) errors << e;
  if (!errors.isEmpty())
    emit failed(tr("%n frame(s) left out of the scores: %1", nullptr, static_cast<int>(errors.size()))
                    .arg(errors.join(QStringLiteral("; "))));
}

void DatasetScorer::onFailed(quint64 generation, const QString& message) {
  --inFlight_;
  if (generation != generation_) {
    ++discardedCount_;
    return;
  }
  emit failed(message);
}

void DatasetScorer::onCancelled(quint64) {
  --inFlight_;
  ++discardedCount_;
}

void DatasetScorer::onProgress(quint64 generation, int done, int total) {
  if (generation == generation_) emit progress(done, total);
}

}  // namespace orchard::gui
