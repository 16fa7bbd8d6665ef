#include "common/mailbox.h"

#include <QCoreApplication>
#include <QEvent>

#include "framework/thread_sanitizer.h"

namespace orchard::gui {

namespace {

QEvent::Type callEventType() {
  static const auto type = static_cast<QEvent::Type>(QEvent::registerEventType());
  return type;
}

// The event is the address both threads agree on: posted after
// happensBefore(this), run (or dropped by the mailbox's deletion, possibly
// in a third thread) after happensAfter(this).
class CallEvent : public QEvent {
 public:
  explicit CallEvent(std::function<void()> call) : QEvent(callEventType()), call_(std::move(call)) {}
  ~CallEvent() override { orchard::happensAfter(this); }  // before call_'s captures are destroyed

  void run() {
    orchard::happensAfter(this);
    call_();
  }

 private:
  std::function<void()> call_;
};

}  // namespace

void Mailbox::post(std::function<void()> call) {
  auto* e = new CallEvent(std::move(call));
  orchard::happensBefore(e);
  QCoreApplication::postEvent(this, e);  // takes the event: deleted after it ran, or with this
}

bool Mailbox::event(QEvent* e) {
  if (e->type() != callEventType()) return QObject::event(e);
  static_cast<CallEvent*>(e)->run();
  return true;
}

}  // namespace orchard::gui
