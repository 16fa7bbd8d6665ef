#pragma once
// The scheduling every pipeline runner shares: one worker thread, requests
// debounced (a slider drag asks on every move), a newer request cancelling
// the running one (CancelToken), and results of older requests dropped
// (generations), so a view only ever shows the newest run. A runner derives
// from this, owns its worker (a QObject living in thread()), and turns the
// worker's queued results into its own typed signal after accept().
#include <QObject>
#include <QString>
#include <QThread>
#include <QTimer>
#include <cstdint>

#include "framework/cancel.h"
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
  // Moves the worker into the thread (deleted there when the thread ends).
  void adoptWorker(QObject* worker);
  // A newer request (or a new input) exists: cancel the running one.
  void supersede();
  // Hands a run to the worker (queued into its thread).
  virtual void dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) = 0;
  // Bookkeeping for the worker's answers, in the GUI thread. accept() is
  // true when the result is current and must be delivered.
  bool accept(quint64 generation);
  void onWorkerFailed(quint64 generation, const QString& message);
  void onWorkerCancelled(quint64 generation);

  QThread thread_;

 private:
  void dispatch();

  QTimer debounce_;
  orchard::ParamSet pending_;
  orchard::CancelToken token_;
  std::uint64_t generation_ = 0;
  int inFlight_ = 0;
  int runCount_ = 0, finishedCount_ = 0, discardedCount_ = 0;
};

}  // namespace orchard::gui
