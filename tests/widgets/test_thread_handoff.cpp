// The three pieces every GUI worker thread goes through (common/mailbox.h,
// worker_thread.h, background_jobs.h): calls run in the right thread, in
// order, and never after their receiver is gone. The payloads are plain,
// unlocked data written in one thread and read in another, so under
// ThreadSanitizer (.ci/tsan) these tests fail if a handoff is not one TSan can
// follow.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QObject>
#include <QThread>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "common/background_jobs.h"
#include "common/mailbox.h"
#include "common/worker_thread.h"
#include "trunks/pipeline_runner.h"
#include "widgets/test_app.h"

using orchard::gui::BackgroundJobs;
using orchard::gui::Mailbox;
using orchard::gui::WorkerThread;
using orchard::gui::testing::ensureApp;

namespace {

// Runs the GUI thread's events until done() or 10 s.
template <typename Done>
bool processUntil(Done done) {
  QElapsedTimer clock;
  clock.start();
  while (!done() && clock.elapsed() < 10000) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  return done();
}

}  // namespace

TEST(ThreadHandoff, MailboxRunsCallsInItsThreadInTheOrderPosted) {
  ensureApp();
  Mailbox box;
  std::vector<int> seen;  // only the GUI thread touches it
  std::vector<int> payload;
  std::thread poster([&] {
    for (int i = 0; i < 500; ++i) {
      payload.push_back(i);  // written here, read in the GUI thread: ordered by post()
      box.post([&seen, &payload, i] {
        EXPECT_EQ(QThread::currentThread(), QCoreApplication::instance()->thread());
        EXPECT_EQ(payload[static_cast<std::size_t>(i)], i);
        seen.push_back(i);
      });
    }
  });
  poster.join();
  ASSERT_TRUE(processUntil([&] { return seen.size() == 500; }));
  for (int i = 0; i < 500; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(ThreadHandoff, CallsPostedToADeletedMailboxAreDroppedNotRun) {
  ensureApp();
  auto token = std::make_shared<int>(7);
  bool ran = false;
  {
    Mailbox box;
    std::thread([&box, &ran, token] { box.post([&ran, token] { ran = true; }); }).join();
    EXPECT_EQ(token.use_count(), 2);  // the posted call holds a copy
  }
  QCoreApplication::processEvents();
  EXPECT_FALSE(ran);
  EXPECT_EQ(token.use_count(), 1);  // its captures were destroyed with the mailbox
}

TEST(ThreadHandoff, RelayDeliversCopiesOfTheSignalsArgumentsInTheMailboxsThread) {
  ensureApp();
  Mailbox box;
  std::vector<std::pair<quint64, QString>> got;
  WorkerThread worker(QStringLiteral("relay-test"));
  auto* emitter = new orchard::gui::TrunkWorker;  // any worker: its failed(generation, message)
  orchard::gui::relay(emitter, &orchard::gui::TrunkWorker::failed, &box, [&got](quint64 g, const QString& m) {
    EXPECT_EQ(QThread::currentThread(), QCoreApplication::instance()->thread());
    got.emplace_back(g, m);
  });
  worker.adopt(emitter);
  worker.post([emitter] {
    QString message;
    for (quint64 i = 0; i < 3; ++i) {
      message += QChar('a' + static_cast<int>(i));
      emit emitter->failed(i, message);  // copied as emitted: it changes next round
    }
  });
  ASSERT_TRUE(processUntil([&] { return got.size() == 3; }));
  EXPECT_EQ(got[0], std::make_pair(quint64{0}, QStringLiteral("a")));
  EXPECT_EQ(got[1], std::make_pair(quint64{1}, QStringLiteral("ab")));
  EXPECT_EQ(got[2], std::make_pair(quint64{2}, QStringLiteral("abc")));
}

TEST(ThreadHandoff, WorkerThreadRunsInOrderAndDeletesWhatItAdoptedInItsThread) {
  ensureApp();
  struct Probe : QObject {
    std::vector<int>* log = nullptr;
    QThread** deletedIn = nullptr;
    ~Probe() override {
      log->push_back(-1);  // the worker's state, touched last in its thread
      *deletedIn = QThread::currentThread();
    }
  };
  // The worker thread's state: written there, read here after the destructor
  // joined it; only the counter is atomic, for waiting.
  std::vector<int> log;
  std::atomic<int> ran{0};
  std::atomic<bool> sleeping{false};
  QThread* ranIn = nullptr;
  QThread* deletedIn = nullptr;
  {
    WorkerThread worker(QStringLiteral("order-test"));
    auto* probe = new Probe;
    probe->log = &log;
    probe->deletedIn = &deletedIn;
    worker.adopt(probe);
    for (int i = 0; i < 200; ++i)
      worker.post([&log, &ran, &ranIn, i] {
        log.push_back(i);
        ranIn = QThread::currentThread();
        ++ran;
      });
    // A call still running when the owner goes is waited for.
    worker.post([&log, &sleeping] {
      sleeping = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      log.push_back(200);
    });
    while (!sleeping) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_EQ(ran.load(), 200);
  }
  ASSERT_EQ(log.size(), 202u);
  for (int i = 0; i <= 200; ++i) EXPECT_EQ(log[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(log.back(), -1);
  EXPECT_NE(ranIn, QCoreApplication::instance()->thread());
  EXPECT_EQ(deletedIn, ranIn);
}

TEST(ThreadHandoff, BackgroundJobsHandBackInTheOwnersThread) {
  ensureApp();
  BackgroundJobs jobs;
  std::vector<int> results;
  for (int j = 0; j < 4; ++j)
    jobs.start([&results, j]() -> BackgroundJobs::Handback {
      auto data = std::make_shared<std::vector<int>>(1000, j);  // made in the job's thread
      return [&results, data] {
        EXPECT_EQ(QThread::currentThread(), QCoreApplication::instance()->thread());
        results.push_back((*data)[999]);
      };
    });
  EXPECT_EQ(jobs.running(), 4);
  ASSERT_TRUE(processUntil([&] { return jobs.running() == 0; }));
  ASSERT_EQ(results.size(), 4u);
  std::sort(results.begin(), results.end());
  EXPECT_EQ(results, (std::vector<int>{0, 1, 2, 3}));
}

TEST(ThreadHandoff, DestroyingBackgroundJobsWaitsAndDropsTheHandback) {
  ensureApp();
  std::atomic<bool> finished{false};
  bool handedBack = false;
  {
    BackgroundJobs jobs;
    jobs.start([&finished, &handedBack]() -> BackgroundJobs::Handback {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      finished = true;
      return [&handedBack] { handedBack = true; };
    });
  }
  EXPECT_TRUE(finished);  // waited for
  QCoreApplication::processEvents();
  EXPECT_FALSE(handedBack);  // its owner is gone
}

TEST(ThreadHandoff, AJobThatThrowsEndsWithoutAHandbackNotACrash) {
  ensureApp();
  BackgroundJobs jobs;
  jobs.start([]() -> BackgroundJobs::Handback { throw std::runtime_error("boom"); });
  EXPECT_TRUE(processUntil([&] { return jobs.running() == 0; }));
}
