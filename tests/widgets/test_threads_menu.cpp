// Parameters > Threads as a user meets it: the entry for the current setting
// is checked, a click sets the stages' worker threads at once and is kept
// for the next start.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QAction>
#include <QMenu>
#include <QSettings>

#include "framework/worker_threads.h"
#include "window/threads_menu.h"

using namespace orchard;
using orchard::gui::testing::ensureApp;

namespace {

QAction* entry(QMenu* menu, int threads) {
  for (QAction* a : menu->actions())
    if (a->isCheckable() && a->data().toInt() == threads) return a;
  return nullptr;
}

}  // namespace

TEST(ThreadsMenu, AClickSetsTheThreadsAtOnceAndTheNextStartKeepsThem) {
  ensureApp();
  const ScopedWorkerThreads restore(workerThreads());
  QSettings().remove("stages/threads");
  QMenu parent;
  QMenu* menu = gui::addThreadsMenu(&parent);
  ASSERT_NE(entry(menu, 0), nullptr);
  EXPECT_TRUE(entry(menu, 0)->isChecked()) << "nothing saved: one per core";
  ASSERT_NE(entry(menu, 1), nullptr);
  entry(menu, 1)->trigger();
  EXPECT_EQ(workerThreads(), 1);
  EXPECT_FALSE(entry(menu, 0)->isChecked());
  EXPECT_EQ(QSettings().value("stages/threads").toInt(), 1);

  setWorkerThreads(0);
  gui::applySavedWorkerThreads();  // the next start
  EXPECT_EQ(workerThreads(), 1);
  QMenu again;
  EXPECT_TRUE(entry(gui::addThreadsMenu(&again), 1)->isChecked());

  // Saved on a larger machine: offered and checked, not silently replaced.
  QSettings().setValue("stages/threads", coreCount() + 6);
  QMenu larger;
  QAction* big = entry(gui::addThreadsMenu(&larger), coreCount() + 6);
  ASSERT_NE(big, nullptr);
  EXPECT_TRUE(big->isChecked());

  entry(menu, 0)->trigger();
  EXPECT_EQ(workerThreads(), coreCount());
  EXPECT_EQ(QSettings().value("stages/threads").toInt(), 0);
  QSettings().remove("stages/threads");
}
