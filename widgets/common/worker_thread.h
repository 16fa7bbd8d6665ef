#pragma once
// One long-lived thread for a GUI object's worker (a pipeline runner's, the
// dataset scorer's, the sweep's): calls posted to it run there one at a time,
// in order; the objects adopted into it are deleted in it when it ends; the
// destructor ends it and waits. Every handoff, the end included, is one that
// ThreadSanitizer can follow (common/mailbox.h), so the worker's state needs
// no lock: only the worker thread touches it.
#include <QString>
#include <QThread>
#include <functional>
#include <vector>

namespace orchard::gui {

class Mailbox;

class WorkerThread {
 public:
  explicit WorkerThread(const QString& name);
  ~WorkerThread();  // the calls not yet run are dropped
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  // Moves object (which must have no parent) into the thread; it is deleted
  // there when the thread ends. From the thread that owns this.
  void adopt(QObject* object);
  // Runs call in the worker thread, after every call posted before it.
  void post(std::function<void()> call);

 private:
  QThread thread_;
  Mailbox* inbox_;
  std::vector<QObject*> adopted_;  // inbox_ first
};

}  // namespace orchard::gui
