#include "common/worker_thread.h"

#include "common/mailbox.h"
#include "framework/thread_sanitizer.h"

namespace orchard::gui {

WorkerThread::WorkerThread(const QString& name) : inbox_(new Mailbox) {
  thread_.setObjectName(name);
  adopt(inbox_);
  // Direct: runs in the worker thread as it ends, so the adopted objects
  // (and the calls still queued to them) are gone before wait() returns,
  // instead of deleteLater's "some time after". TSan is told of both ends:
  // adopted_ was filled before quit(), and all of this happens before the
  // destructor goes on.
  QObject::connect(&thread_, &QThread::finished, [this] {
    orchard::happensAfter(&adopted_);
    for (auto it = adopted_.rbegin(); it != adopted_.rend(); ++it) delete *it;
    adopted_.clear();
    orchard::happensBefore(this);
  });
  thread_.start();
}

WorkerThread::~WorkerThread() {
  orchard::happensBefore(&adopted_);
  thread_.quit();
  thread_.wait();
  orchard::happensAfter(this);
}

void WorkerThread::adopt(QObject* object) {
  object->moveToThread(&thread_);
  adopted_.push_back(object);
}

void WorkerThread::post(std::function<void()> call) { inbox_->post(std::move(call)); }

}  // namespace orchard::gui
