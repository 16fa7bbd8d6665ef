#include "common/background_jobs.h"

namespace orchard::gui {

BackgroundJobs::~BackgroundJobs() {
  for (auto& [id, thread] : threads_) thread.join();
}

void BackgroundJobs::start(std::function<Handback()> work) {
  const int id = nextId_++;
  threads_.emplace(id, std::thread([this, id, work = std::move(work)] {
    Handback handback;
    try {
      handback = work();
    } catch (...) {
      // nothing to hand back; the owner still learns the job ended (running())
    }
    results_.post([this, id, handback = std::move(handback)] {
      finish(id);
      if (handback) handback();
    });
  }));
}

// The job's thread posted its handback as its last act: joining it here waits
// at most for its return.
void BackgroundJobs::finish(int id) {
  auto it = threads_.find(id);
  it->second.join();
  threads_.erase(it);
}

}  // namespace orchard::gui
