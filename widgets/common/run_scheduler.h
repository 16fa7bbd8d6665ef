#pragma once
// The scheduling every pipeline runner shares: one worker thread, requests
// debounced (a slider drag asks on every move), a newer request cancelling
// the running one (CancelToken), and results of older requests dropped
// (generations), so a view only ever shows the newest run. A runner derives
// from this, adopts its worker (a QObject living in the worker thread), posts
// it calls and turns its done() answers into its own typed signal after
// accept().
#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <functional>

#include "common/mailbox.h"
#include "common/worker_thread.h"
#include "framework/cancel.h"
#include "framework/errors.h"
#include "framework/params.h"

namespace orchard::gui {

class RunScheduler : public QObject {
  Q_OBJECT

 public:
  RunScheduler(const QString& threadName, QObject* parent = nullptr);
  ~RunScheduler() override;  // cancels and joins the worker thread

  // Debounced: the run starts debounceMs() after the last request.
  void requestRun(const orchard::ParamSet& params);
  // Starts now (loading a file, pressing "Run"); still supersedes older runs.
  void runNow(const orchard::ParamSet& params);
  void cancel();  // the running and pending requests are dropped

  void setDebounceMs(int ms) { debounce_.setInterval(ms); }
  int debounceMs() const { return debounce_.interval(); }

  // For tests and the status bar.
  int runCount() const { return runCount_; }              // runs handed to the worker
  int finishedCount() const { return finishedCount_; }    // results delivered
  int discardedCount() const { return discardedCount_; }  // stale or cancelled results dropped
  std::uint64_t generation() const { return generation_; }
  bool busy() const { return inFlight_ > 0 || debounce_.isActive(); }

 signals:
  void started(quint64 generation);
  void failed(const QString& message);  // a stage threw (bad input, no ground plane...)

 protected:
  // Moves worker into the worker thread (deleted there when it ends). Its
  // done(generation, ...) answers go to onDone, its failed(generation,
  // message) and cancelled(generation) ones to the bookkeeping below, all in
  // this object's thread.
  template <typename Worker, typename OnDone>
  Worker* adoptWorker(Worker* worker, OnDone onDone) {
    relay(worker, &Worker::done, &replies_, std::move(onDone));
    relay(worker, &Worker::failed, &replies_, [this](quint64 g, const QString& m) { onWorkerFailed(g, m); });
    relay(worker, &Worker::cancelled, &replies_, [this](quint64 g) { onWorkerCancelled(g); });
    workerThread_.adopt(worker);
    return worker;
  }
  // Runs call in the worker thread, after the calls posted before it.
  void postToWorker(std::function<void()> call) { workerThread_.post(std::move(call)); }
  // A newer request (or a new input) exists: cancel the running one.
  void supersede();
  // Hands a run to the worker (postToWorker).
  virtual void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) = 0;
  // Bookkeeping for the worker's answers, in the GUI thread. accept() is
  // true when the result is current and must be delivered.
  bool accept(quint64 generation);
  void onWorkerFailed(quint64 generation, const QString& message);
  void onWorkerCancelled(quint64 generation);

 private:
  void dispatch();

  QTimer debounce_;
  orchard::ParamSet pending_;
  orchard::CancelToken token_;
  std::uint64_t generation_ = 0;
  int inFlight_ = 0;
  int runCount_ = 0, finishedCount_ = 0, discardedCount_ = 0;
  // Last, so destroyed first: the worker thread has ended (and can post no
  // more answers) before the mailbox it answers to goes.
  Mailbox replies_;
  WorkerThread workerThread_;
};

// The body of every worker's run, in the worker thread: a run superseded
// while queued does not start (the stage cache keeps the last complete run's
// outputs), a frame that cannot run fails with `inputError` (empty: it can),
// and runAndEmit() -- the pipeline's run and the worker's done() -- ends in a
// result, a cancel or an error, each through the worker's own signals.
template <typename Worker, typename RunAndEmit>
void runOnWorker(Worker& worker, quint64 generation, const orchard::CancelToken& cancel, const QString& inputError,
                 RunAndEmit runAndEmit) {
  if (cancel.cancelled()) {
    emit worker.cancelled(generation);
    return;
  }
  if (!inputError.isEmpty()) {
    emit worker.failed(generation, inputError);
    return;
  }
  try {
    runAndEmit();
  } catch (const orchard::Cancelled&) {
    emit worker.cancelled(generation);
  } catch (const std::exception& e) {
    emit worker.failed(generation, QString::fromStdString(e.what()));
  }
}

}  // namespace orchard::gui
