// The window as a user meets it: messages go to one non-modal log, each once;
// demo mode runs through a mixed frame list without a single dialog and
// leaving it restores the layout exactly.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QDialog>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "common/frame_list.h"
#include "common/workbench.h"
#include "io/cloud_io.h"
#include "stereo/stereo_scenes.h"
#include "synth/orchard_scene.h"
#include "test_temp.h"
#include "window/demo_mode.h"
#include "window/main_window.h"
#include "window/message_log.h"

using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

MainWindow::Options plainOptions(QStringList files = {}) {
  MainWindow::Options o;
  o.files = std::move(files);
  o.restoreLayout = false;  // not the layout a previous run left in QSettings
  return o;
}

// A trunk cloud, a stereo pair and a file that is not a cloud: three frames
// three pipelines read (or fail to).
QStringList mixedFrames(const std::string& suite) {
  const fs::path dir = orchard::testing::scratchDir(suite);
  orchard::OrchardSceneOptions o;
  o.seed = 3;
  o.camera.width = 320;
  o.camera.height = 180;
  const std::string cloud = (dir / "orchard_s3.pcd").string();
  orchard::savePcd(orchard::renderOrchard(o).cloud, cloud);
  const std::string corrupt = (dir / "broken.pcd").string();
  std::ofstream(corrupt) << "# .PCD v0.7\nFIELDS x y z\nthis is not a cloud\n";
  orchard::stereo::StereoTrunkOptions so;
  so.seed = 5;
  const std::string pair = orchard::stereo::writeStereoScene(orchard::stereo::renderStereoTrunk(so), (dir / "pair").string(), "w");
  return {QString::fromStdString(cloud), QString::fromStdString(corrupt), QString::fromStdString(pair)};
}

int dialogsShown() {
  int n = 0;
  for (QWidget* w : QApplication::topLevelWidgets())
    if (w->isVisible() && qobject_cast<QDialog*>(w)) ++n;
  return n + (QApplication::activeModalWidget() ? 1 : 0);
}

}  // namespace

TEST(MessageLog, ARepeatedMessageIsOneRowWithItsCount) {
  ensureApp();
  MessageLog log;
  QSignalSpy unread(&log, &MessageLog::unreadChanged);
  log.post(MessageLog::Level::Error, "a.pcd: not a cloud");
  log.post(MessageLog::Level::Warning, "b.pcd: few points");
  log.post(MessageLog::Level::Error, "a.pcd: not a cloud");
  ASSERT_EQ(log.count(), 2);
  EXPECT_EQ(log.messageAt(1), "a.pcd: not a cloud");  // the repeat moves to the end
  EXPECT_EQ(log.repeatsAt(1), 2);
  EXPECT_TRUE(log.item(1)->text().contains("×2"));
  EXPECT_EQ(log.unread(), 3);
  log.post(MessageLog::Level::Info, "Pipeline: stereo");  // listed, but asks for no attention
  EXPECT_EQ(log.count(), 3);
  EXPECT_EQ(log.unread(), 3);
  log.markRead();
  EXPECT_EQ(log.unread(), 0);
  EXPECT_EQ(unread.last().at(0).toInt(), 0);
}

TEST(MainWindow, ALoadErrorIsOneMessageAndNoDialog) {
  ensureApp();
  const QStringList frames = mixedFrames("MainWindowError");
  MainWindow w(plainOptions({frames[0], frames[1]}));
  w.resize(1600, 1000);
  w.show();
  int maxDialogs = 0;
  for (int round = 0; round < 3; ++round) {  // back and forth over the bad frame
    w.frames()->setCurrentRow(1);
    for (int i = 0; i < 20; ++i) maxDialogs = std::max(maxDialogs, dialogsShown()), QTest::qWait(25);
    w.frames()->setCurrentRow(0);
    QTest::qWait(100);
  }
  EXPECT_EQ(maxDialogs, 0);
  // The load error: one row, counting the three loads once each (it used to
  // come twice per load, from the loader and from the window). The dataset
  // scorer's "leaves out a frame" is a message of its own.
  const QString bad = frames[1];
  int rows = 0;
  for (int r = 0; r < w.messages()->count(); ++r)
    if (w.messages()->messageAt(r).startsWith(bad)) {
      ++rows;
      EXPECT_EQ(w.messages()->repeatsAt(r), 3) << w.messages()->messageAt(r).toStdString();
    }
  EXPECT_EQ(rows, 1);
  EXPECT_GT(w.messages()->unread(), 0);
}

TEST(MainWindow, DemoModeRunsThroughMixedFramesWithoutADialog) {
  ensureApp();
  MainWindow w(plainOptions(mixedFrames("MainWindowDemo")));
  w.resize(1600, 1000);
  w.show();
  QTest::qWait(200);
  w.demo()->setInterval(150);
  w.toggleDemoMode();
  ASSERT_TRUE(w.demo()->active());
  QSet<QString> pipelines;
  int maxDialogs = 0;
  // Twice round the list: the cloud (trunks), the broken file, the pair (stereo).
  for (int i = 0; i < 120 && w.frames()->currentRow() >= 0; ++i) {
    maxDialogs = std::max(maxDialogs, dialogsShown());
    pipelines.insert(w.activeWorkbench().name());
    QTest::qWait(25);
  }
  EXPECT_EQ(maxDialogs, 0);
  EXPECT_TRUE(pipelines.contains("trunks"));
  EXPECT_TRUE(pipelines.contains("stereo"));
  // The title names the paper and the frame.
  auto* banner = w.findChild<QLabel*>("demoBanner");
  ASSERT_NE(banner, nullptr);
  EXPECT_TRUE(banner->isVisible());
  EXPECT_TRUE(banner->text().contains(w.activeWorkbench().title())) << banner->text().toStdString();
  EXPECT_TRUE(banner->text().contains("of 3")) << banner->text().toStdString();
  w.toggleDemoMode();
}

TEST(MainWindow, DemoModeShowsOnlyTheViewsAndLeavingRestoresTheExactLayout) {
  ensureApp();
  MainWindow w(plainOptions());
  w.resize(1600, 1000);
  w.show();
  QTest::qWait(300);
  // A layout of the user's own: the frames tab raised, the results dock resized.
  auto* frames = w.findChild<QDockWidget*>("Frames");
  ASSERT_NE(frames, nullptr);
  frames->raise();
  QTest::qWait(50);
  const QByteArray state = w.saveState();
  const QSize size = w.size();
  w.restoreState(state);  // the layout the user sees is one saveState gives back
  QTest::qWait(50);
  ASSERT_EQ(w.saveState(), state);
  const QFont font = w.centralWidget()->font();
  for (int round = 0; round < 2; ++round) {  // F11 twice, twice
    QTest::keyClick(&w, Qt::Key_F11);
    QTest::qWait(100);
    ASSERT_TRUE(w.demo()->active());
    for (QDockWidget* d : w.findChildren<QDockWidget*>()) EXPECT_FALSE(d->isVisible()) << d->objectName().toStdString();
    EXPECT_FALSE(w.menuBar()->isVisible());
    QTest::keyClick(&w, Qt::Key_F11);
    QTest::qWait(700);  // the window system may resize the window for a while
    ASSERT_FALSE(w.demo()->active());
    EXPECT_EQ(w.saveState(), state);
    // The window's own size (saveGeometry's frame position depends on the
    // platform's window decorations, which the offscreen platform invents).
    EXPECT_EQ(w.size(), size);
    EXPECT_TRUE(w.menuBar()->isVisible());
    EXPECT_EQ(w.centralWidget()->font(), font);
  }
  // Esc leaves it too.
  QTest::keyClick(&w, Qt::Key_F11);
  QTest::qWait(50);
  QTest::keyClick(&w, Qt::Key_Escape);
  QTest::qWait(700);
  EXPECT_FALSE(w.demo()->active());
  EXPECT_EQ(w.saveState(), state);
}
