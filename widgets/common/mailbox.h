#pragma once
// A queued call from one thread to another that ThreadSanitizer can follow.
//
// QMetaObject::invokeMethod(…, Qt::QueuedConnection) and queued signals hand
// their arguments over through Qt's posted-event queue, which Debian's
// (uninstrumented) Qt guards with a futex-based mutex TSan cannot see: every
// handoff of the GUI's worker threads was reported as a race. A Mailbox posts
// an event of its own instead, and tells TSan of the ordering the queue gives
// (framework/thread_sanitizer.h), so a TSan run reports only races of our own
// making. Without TSan it is one posted event, as invokeMethod is.
#include <QObject>
#include <functional>

namespace orchard::gui {

class Mailbox : public QObject {
 public:
  explicit Mailbox(QObject* parent = nullptr) : QObject(parent) {}

  // Runs call in this object's thread, after the calls posted before it.
  // Any thread may post while the mailbox exists; calls not yet run when it
  // is deleted are dropped, never run.
  void post(std::function<void()> call);

 protected:
  bool event(QEvent* e) override;
};

// Connects sender's signal so that fn(args...) runs in to's thread, with
// copies of the signal's arguments: a queued connection TSan can follow.
// The copies are made in the emitting thread, when it emits.
template <typename Sender, typename... Args, typename Fn>
QMetaObject::Connection relay(Sender* sender, void (Sender::*signal)(Args...), Mailbox* to, Fn fn) {
  return QObject::connect(
      sender, signal, sender, [to, fn](Args... args) { to->post([fn, args...] { fn(args...); }); },
      Qt::DirectConnection);
}

}  // namespace orchard::gui
