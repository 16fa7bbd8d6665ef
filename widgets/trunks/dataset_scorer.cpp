#include "trunks/dataset_scorer.h"

#include <chrono>

#include "framework/cloud.h"
#include "framework/errors.h"
#include "trunks/trunk_dataset_score.h"

namespace orchard::gui {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void DatasetScorerWorker::setInputs(std::vector<orchard::trunks::TrunkBatchInput> inputs) {
  inputs_ = std::move(inputs);
  frames_.clear();
  frames_.resize(inputs_.size());
  for (std::size_t i = 0; i < inputs_.size(); ++i) frames_[i].setCloud(inputs_[i].cloud);
  committed_ = false;
  accepted_.clear();
  reports_.clear();
  frameErrors_.clear();
}

void DatasetScorerWorker::setTruth(int frameIndex, std::optional<orchard::FrameTruth> truth) {
  // The scorer checked the index against the inputs it last sent; inputs are
  // replaced only through this same queue, so it is still valid here.
  if (frameIndex >= 0 && frameIndex < static_cast<int>(inputs_.size()))
    inputs_[static_cast<std::size_t>(frameIndex)].truth = std::move(truth);
}

DatasetScore DatasetScorerWorker::score(quint64 generation) const {
  std::vector<std::optional<orchard::FrameTruth>> truths;
  std::vector<bool> skip;
  truths.reserve(inputs_.size());
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    truths.push_back(inputs_[i].truth);
    skip.push_back(!frameErrors_[i].isEmpty());
  }
  const auto s = orchard::trunks::scoreTrunkDetections(accepted_, truths, options_, skip);
  DatasetScore out;
  out.total = s.total;
  out.perFrame = s.perFrame;
  out.accepted = accepted_;
  out.annotatedFrames = s.annotatedFrames;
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
  const auto& pipeline = orchard::trunks::trunkPipeline();
  const int n = static_cast<int>(frames_.size());
  std::vector<std::vector<orchard::DetectedTrunk>> accepted(frames_.size());
  std::vector<orchard::RunReport> reports(frames_.size());
  std::vector<QString> errors(frames_.size());
  try {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      try {
        reports[k] = pipeline.run(params, frames_[k], cancel);
        accepted[k] = orchard::trunks::acceptedTrunks(frames_[k]);
      } catch (const orchard::Cancelled&) {
        throw;
      } catch (const std::exception& e) {
        // One unreadable frame must not hide the others' scores.
        errors[k] = QString::fromStdString(inputs_[k].name + ": " + e.what());
      }
      emit progress(generation, i + 1, n);
    }
    committed_ = true;
    params_ = params;
    accepted_ = std::move(accepted);
    reports_ = std::move(reports);
    frameErrors_ = std::move(errors);
    DatasetScore out = score(generation);
    out.reports = reports_;
    out.ms = msSince(t0);
    emit done(generation, out);
  } catch (const orchard::Cancelled&) {
    emit cancelled(generation);
  } catch (const std::exception& e) {
    emit failed(generation, QString::fromStdString(e.what()));
  }
}

void DatasetScorerWorker::rescore(quint64 generation) {
  if (!committed_) {  // nothing ran yet: the first run will score the new truth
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

DatasetScorer::DatasetScorer(QObject* parent) : QObject(parent) {
  qRegisterMetaType<DatasetScore>();
  debounce_.setSingleShot(true);
  // A little longer than the runner's: the dataset run is the slower of the
  // two and should not start on every slider step the live view still shows.
  debounce_.setInterval(150);
  connect(&debounce_, &QTimer::timeout, this, &DatasetScorer::dispatch);

  worker_ = new DatasetScorerWorker;
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &DatasetScorerWorker::done, this, &DatasetScorer::onDone);
  connect(worker_, &DatasetScorerWorker::failed, this, &DatasetScorer::onFailed);
  connect(worker_, &DatasetScorerWorker::cancelled, this, &DatasetScorer::onCancelled);
  connect(worker_, &DatasetScorerWorker::progress, this, &DatasetScorer::onProgress);
  thread_.setObjectName(QStringLiteral("dataset-scorer"));
  thread_.start();
}

DatasetScorer::~DatasetScorer() {
  cancel();
  thread_.quit();
  thread_.wait();
}

void DatasetScorer::supersede() {
  ++generation_;
  token_.cancel();
}

void DatasetScorer::setInputs(std::vector<orchard::trunks::TrunkBatchInput> inputs) {
  supersede();
  frameCount_ = static_cast<int>(inputs.size());
  last_.reset();
  DatasetScorerWorker* w = worker_;
  QMetaObject::invokeMethod(
      worker_, [w, inputs = std::move(inputs)]() mutable { w->setInputs(std::move(inputs)); },
      Qt::QueuedConnection);
}

void DatasetScorer::updateTruth(int frameIndex, std::optional<orchard::FrameTruth> truth) {
  if (frameIndex < 0 || frameIndex >= frameCount_) {
    emit failed(tr("no frame %1 to update the ground truth of (%2 frames)").arg(frameIndex).arg(frameCount_));
    return;
  }
  DatasetScorerWorker* w = worker_;
  QMetaObject::invokeMethod(
      worker_,
      [w, frameIndex, truth = std::move(truth)]() mutable { w->setTruth(frameIndex, std::move(truth)); },
      Qt::QueuedConnection);
  if (debounce_.isActive()) return;  // the pending run reads the new truth
  // A running run scores against the old truth: its result becomes stale, but
  // it is not cancelled, so it still commits the detections re-scored next.
  ++generation_;
  const quint64 generation = generation_;
  ++inFlight_;
  QMetaObject::invokeMethod(
      worker_, [w, generation] { w->rescore(generation); }, Qt::QueuedConnection);
}

void DatasetScorer::setEvalOptions(const orchard::TrunkEvalOptions& options) {
  DatasetScorerWorker* w = worker_;
  QMetaObject::invokeMethod(
      worker_, [w, options] { w->setEvalOptions(options); }, Qt::QueuedConnection);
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
  DatasetScorerWorker* w = worker_;
  QMetaObject::invokeMethod(
      worker_, [w, generation, params = pending_, token = token_] { w->run(generation, params, token); },
      Qt::QueuedConnection);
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
