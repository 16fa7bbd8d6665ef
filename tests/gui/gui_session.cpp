// A user's session with the real window under Xvfb, driven by QTest events,
// checked on the screen's own pixels (QScreen::grabWindow reads what the X
// server shows, not what a widget would render if asked): open frames, see
// the 3D view without touching it, ...
#include <gtest/gtest.h>

#include <QApplication>
#include <QScreen>
#include <QSignalSpy>
#include <QTest>
#include <QWindow>
#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLWidget>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/cloud_view.h"
#include "common/frame_list.h"
#include "common/view_policy.h"
#include "common/workbench.h"
#include "io/cloud_io.h"
#include "synth/orchard_scene.h"
#include "test_temp.h"
#include "window/main_window.h"

using namespace orchard::gui;
namespace fs = std::filesystem;

namespace {

QString shotDir() {
  const QByteArray d = qgetenv("ORCHARD_GUI_SHOTS");  // where the screenshots go (the README's come from here)
  return d.isEmpty() ? QString::fromStdString(orchard::testing::scratchDir("GuiSession").string()) : QString(d);
}

// What the X server shows inside `w` (its own pixels on screen).
QImage onScreen(QWidget* w) {
  QWidget* top = w->window();
  const QPoint at = w->mapTo(top, QPoint(0, 0));
  return top->windowHandle()->screen()->grabWindow(top->winId(), at.x(), at.y(), w->width(), w->height()).toImage();
}

// The fraction of pixels that differ from the image's most common colour.
double nonBlank(const QImage& image) {
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  std::map<QRgb, std::size_t> counts;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) ++counts[img.pixel(x, y) & 0xF0F0F0u];
  std::size_t most = 0, all = 0;
  for (const auto& [c, n] : counts) most = std::max(most, n), all += n;
  return all ? 1.0 - static_cast<double>(most) / static_cast<double>(all) : 0;
}

std::string orchardFile(const std::string& name, std::uint64_t seed) {
  const fs::path path = orchard::testing::scratchDir("GuiSession") / name;
  if (!fs::exists(path)) {
    orchard::OrchardSceneOptions o;
    o.seed = seed;
    o.camera.width = 640;
    o.camera.height = 360;
    orchard::savePcd(orchard::renderOrchard(o).cloud, path.string());
  }
  return path.string();
}

// The one view of type T the user sees (every pipeline's workbench has its own).
template <class T>
T* visible(QWidget& w) {
  for (T* v : w.findChildren<T*>())
    if (v->isVisible()) return v;
  return nullptr;
}

MainWindow::Options options(QStringList files) {
  MainWindow::Options o;
  o.files = std::move(files);
  o.restoreLayout = false;
  return o;
}

bool waitRun(MainWindow& w, int ms = 30000) {
  QSignalSpy done(&w.activeWorkbench(), &PipelineWorkbench::runFinished);
  return done.wait(ms);
}

}  // namespace

TEST(GuiSession, The3DViewShowsACloudOpenedOnTheCommandLineWithoutBeingTouched) {
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7))}));
  w.resize(1600, 1000);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(waitRun(w));
  QTest::qWait(500);
  CloudView* cloud = visible<CloudView>(w);
  ASSERT_NE(cloud, nullptr);
  const QImage shot = onScreen(cloud);
  shot.save(shotDir() + "/first-show-3d.png");
  EXPECT_GT(nonBlank(shot), 0.2) << "the 3D view on screen is blank";
}

// The fraction of pixels that differ by more than a little between two shots.
double changed(const QImage& a, const QImage& b) {
  const QImage x = a.convertToFormat(QImage::Format_RGB32), y = b.convertToFormat(QImage::Format_RGB32);
  if (x.size() != y.size()) return 1;
  std::size_t n = 0, diff = 0;
  for (int r = 0; r < x.height(); r += 2)
    for (int c = 0; c < x.width(); c += 2, ++n) {
      const QRgb p = x.pixel(c, r), q = y.pixel(c, r);
      diff += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) + std::abs(qBlue(p) - qBlue(q)) > 40;
    }
  return n ? static_cast<double>(diff) / static_cast<double>(n) : 0;
}

// A left-button drag across the 3D view: the camera turns.
void orbit(CloudView* view) {
  QWidget* gl = view->findChild<QOpenGLWidget*>();
  ASSERT_NE(gl, nullptr);
  const QPoint from(gl->width() / 2, gl->height() / 2), to = from + QPoint(gl->width() / 4, gl->height() / 8);
  QTest::mousePress(gl, Qt::LeftButton, {}, from);
  for (int i = 1; i <= 10; ++i) {
    QMouseEvent move(QEvent::MouseMove, from + (to - from) * i / 10, gl->mapToGlobal(from + (to - from) * i / 10),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(gl, &move);
  }
  QTest::mouseRelease(gl, Qt::LeftButton, {}, to);
  QTest::qWait(300);
}

bool showFrame(MainWindow& w, int row) {
  QSignalSpy done(&w.activeWorkbench(), &PipelineWorkbench::runFinished);
  w.frames()->setCurrentRow(row);
  const bool ok = done.wait(30000);
  QTest::qWait(300);
  return ok;
}

TEST(GuiSession, ANewFrameIsFittedUnlessTheUserKeepsTheView) {
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7)), QString::fromStdString(orchardFile("b.pcd", 8))}));
  w.resize(1600, 1000);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(waitRun(w));
  QTest::qWait(300);
  CloudView* view = visible<CloudView>(w);
  ASSERT_NE(view, nullptr);
  const QImage fitted = onScreen(view);
  orbit(view);
  const QImage turned = onScreen(view);
  ASSERT_GT(changed(fitted, turned), 0.2) << "the drag did not turn the camera";
  // Off (the default): the next frame and back, and the view is fitted again.
  ASSERT_TRUE(showFrame(w, 1));
  ASSERT_TRUE(showFrame(w, 0));
  EXPECT_LT(changed(fitted, onScreen(view)), 0.02);
  // On: the turned camera stays.
  orbit(view);
  const QImage turnedAgain = onScreen(view);
  setKeepViewsAcrossFrames(true);
  ASSERT_TRUE(showFrame(w, 1));
  ASSERT_TRUE(showFrame(w, 0));
  setKeepViewsAcrossFrames(false);
  EXPECT_LT(changed(turnedAgain, onScreen(view)), 0.02);
  EXPECT_GT(changed(fitted, onScreen(view)), 0.2);
}

TEST(GuiSession, AFrameThatFailsToLoadShowsItsErrorInsteadOfThePreviousFrame) {
  const fs::path bad = orchard::testing::scratchDir("GuiSession") / "broken.pcd";
  std::ofstream(bad) << "# .PCD v0.7\nFIELDS x y z\nnot a cloud\n";
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7)), QString::fromStdString(bad.string())}));
  w.resize(1600, 1000);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(waitRun(w));
  w.frames()->setCurrentRow(1);
  QTest::qWait(500);
  auto* error = w.findChild<QLabel*>("loadError");
  ASSERT_NE(error, nullptr);
  EXPECT_TRUE(error->isVisible());
  EXPECT_TRUE(error->text().contains("broken.pcd"));
  EXPECT_EQ(visible<CloudView>(w), nullptr) << "the previous frame's 3D view is still on screen";
  ASSERT_TRUE(showFrame(w, 0));
  EXPECT_FALSE(error->isVisible());
  EXPECT_GT(nonBlank(onScreen(visible<CloudView>(w))), 0.2);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
