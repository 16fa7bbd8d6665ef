#pragma once
// Jobs that each run on a thread of their own (a frame's load, a dataset's,
// a re-observation) and hand their result back to the thread that owns the
// BackgroundJobs, normally the GUI thread. A job works on copies of what it
// reads, never on its owner; what it hands back runs in the owner's thread,
// where it may touch the owner. Destroying the BackgroundJobs waits for the
// running jobs and drops what they have not handed back yet, so a handback
// never outlives its owner (no QPointer check needed).
//
// std::thread, whose start and join ThreadSanitizer sees, and a Mailbox for
// the handback (common/mailbox.h), so TSan follows every handoff.
#include <functional>
#include <map>
#include <thread>

#include "common/mailbox.h"

namespace orchard::gui {

class BackgroundJobs {
 public:
  using Handback = std::function<void()>;

  BackgroundJobs() = default;
  ~BackgroundJobs();  // waits for the running jobs
  BackgroundJobs(const BackgroundJobs&) = delete;
  BackgroundJobs& operator=(const BackgroundJobs&) = delete;

  // Runs work on a new thread; the Handback it returns (if any) runs in this
  // object's thread afterwards. work should catch what it can report: an
  // exception that escapes it is handed back as nothing, not a crash.
  void start(std::function<Handback()> work);
  // Jobs started whose handback has not run yet.
  int running() const { return static_cast<int>(threads_.size()); }

 private:
  void finish(int id);

  Mailbox results_;
  std::map<int, std::thread> threads_;  // only touched in the owner's thread
  int nextId_ = 0;
};

}  // namespace orchard::gui
