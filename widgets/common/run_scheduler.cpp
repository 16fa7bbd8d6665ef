#include "common/run_scheduler.h"

namespace orchard::gui {

RunScheduler::RunScheduler(const QString& threadName, QObject* parent) : QObject(parent), workerThread_(threadName) {
  debounce_.setSingleShot(true);
  debounce_.setInterval(120);  // long enough to skip drag steps, short enough to feel live
  connect(&debounce_, &QTimer::timeout, this, &RunScheduler::dispatch);
}

// workerThread_'s destructor then ends the thread and waits for it.
RunScheduler::~RunScheduler() { cancel(); }  // a long stage notices at its next check() and unwinds

void RunScheduler::supersede() {
  ++generation_;
  token_.cancel();
}

void RunScheduler::requestRun(const orchard::ParamSet& params) {
  supersede();
  pending_ = params;
  debounce_.start();  // restarts: only the last request of a drag runs
}

void RunScheduler::runNow(const orchard::ParamSet& params) {
  supersede();
  pending_ = params;
  debounce_.stop();
  dispatch();
}

void RunScheduler::cancel() {
  supersede();
  debounce_.stop();
}

void RunScheduler::dispatch() {
  token_ = orchard::CancelToken();  // the superseded run keeps its cancelled token
  ++runCount_;
  ++inFlight_;
  emit started(generation_);
  dispatchRun(generation_, pending_, token_);
}

bool RunScheduler::accept(quint64 generation) {
  --inFlight_;
  if (generation != generation_) {  // a newer request exists: this result is stale
    ++discardedCount_;
    return false;
  }
  ++finishedCount_;
  return true;
}

void RunScheduler::onWorkerFailed(quint64 generation, const QString& message) {
  --inFlight_;
  if (generation != generation_) {
    ++discardedCount_;
    return;
  }
  emit failed(message);
}

void RunScheduler::onWorkerCancelled(quint64) {
  --inFlight_;
  ++discardedCount_;
}

}  // namespace orchard::gui
