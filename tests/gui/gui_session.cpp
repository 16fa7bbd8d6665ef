// A user's session with the real window under Xvfb, driven by QTest events,
// checked on the screen's own pixels (QScreen::grabWindow reads what the X
// server shows, not what a widget would render if asked): open frames, see
// the 3D view without touching it, ...
#include <gtest/gtest.h>

#include <QApplication>
#include <QScreen>
#include <QSlider>
#include <QSignalSpy>
#include <QTest>
#include <QWindow>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTabWidget>
#include <QMouseEvent>
#include <QOpenGLWidget>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/bag_dialog.h"
#include "common/bag_time_slider.h"
#include "common/cloud_view.h"
#include "io/bag/bag_writer.h"
#include "annotation/frame_truth.h"
#include "common/annotation_document.h"
#include "common/frame_list.h"
#include "common/param_model.h"
#include "common/sweep_panel.h"
#include "trunks/detection_table.h"
#include "trunks/polar_view.h"
#include "trunks/trunk_workbench.h"
#include "window/demo_mode.h"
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
// The one on screen: every pipeline has its own views and parameter panel
// (two panels have a "t_o" box), of which only the shown one is visible.
template <class T>
T* visible(QWidget& w, const QString& name = {}) {
  for (T* v : w.findChildren<T*>(name))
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

// The window at the size the app opens with, on screen, after its first run.
bool showAndRun(MainWindow& w) {
  w.resize(1600, 1000);
  w.show();
  return QTest::qWaitForWindowExposed(&w) && waitRun(w);
}

}  // namespace

TEST(GuiSession, The3DViewShowsACloudOpenedOnTheCommandLineWithoutBeingTouched) {
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7))}));
  ASSERT_TRUE(showAndRun(w));
  QTest::qWait(500);
  CloudView* cloud = visible<CloudView>(w);
  ASSERT_NE(cloud, nullptr);
  const QImage shot = onScreen(cloud);
  shot.save(shotDir() + "/first-show-3d.png");
  EXPECT_GT(nonBlank(shot), 0.2) << "the 3D view on screen is blank";
}

namespace {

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

}  // namespace

TEST(GuiSession, ANewFrameIsFittedUnlessTheUserKeepsTheView) {
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7)), QString::fromStdString(orchardFile("b.pcd", 8))}));
  ASSERT_TRUE(showAndRun(w));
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

// A robot recording: the window asks for its topic, the user clicks Open,
// and its clouds show in the 3D view like files; the time slider under the
// frame list goes to another frame, and the view changes with it.
TEST(GuiSession, ARecordingOpensThroughItsTopicDialogAndItsFramesShowLikeFiles) {
  const std::string bag = (orchard::testing::scratchDir("GuiSession") / "orchard.bag").string();
  std::vector<orchard::bag::OutMessage> m;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t t = 1690000000LL * 1000000000LL + i * 500000000LL;
    m.push_back({"/zed/points", t, orchard::bag::cloudMessage(orchard::loadCloud(orchardFile("bag" + std::to_string(i) + ".pcd", 20 + i)), t, "zed")});
  }
  orchard::bag::writeRos1Bag(bag, m);
  MainWindow w(options({QString::fromStdString(bag)}));
  w.resize(1600, 1000);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  BagDialog* dialog = nullptr;
  for (int i = 0; i < 100 && !(dialog && dialog->isVisible()); ++i) QTest::qWait(20), dialog = w.findChild<BagDialog*>();
  ASSERT_TRUE(dialog && dialog->isVisible()) << "opening a bag shows its topics";
  ASSERT_TRUE(QTest::qWaitForWindowExposed(dialog));
  QTest::qWait(200);
  const QImage dialogShot = dialog->windowHandle()->screen()->grabWindow(dialog->winId()).toImage();
  dialogShot.save(shotDir() + "/bag-dialog.png");
  EXPECT_GT(nonBlank(dialogShot), 0.05) << "the dialog on screen is blank";
  QPushButton* open = nullptr;
  for (QPushButton* b : dialog->findChildren<QPushButton*>())
    if (b->text().remove('&') == "Open") open = b;
  ASSERT_TRUE(open && open->isEnabled());
  QSignalSpy done(&w.activeWorkbench(), &PipelineWorkbench::runFinished);
  QTest::mouseClick(open, Qt::LeftButton);
  ASSERT_TRUE(done.wait(30000));
  QTest::qWait(500);
  ASSERT_EQ(w.frames()->count(), 3);
  CloudView* cloud = visible<CloudView>(w);
  ASSERT_NE(cloud, nullptr);
  const QImage first = onScreen(cloud);
  EXPECT_GT(nonBlank(first), 0.2) << "the bag's first cloud is not on screen";
  auto* slider = w.findChild<BagTimeSlider*>();
  ASSERT_TRUE(slider && slider->isVisible());
  QSignalSpy next(&w.activeWorkbench(), &PipelineWorkbench::runFinished);
  slider->slider()->setValue(1000);  // the frame 1 s after the first
  ASSERT_TRUE(next.wait(30000));
  QTest::qWait(500);
  EXPECT_EQ(w.frames()->currentRow(), 2);
  EXPECT_EQ(slider->text(), "+1.000 s of 1.000 s, frame 3 of 3");
  const QImage last = onScreen(cloud);
  EXPECT_GT(nonBlank(last), 0.2);
  EXPECT_GT(changed(first, last), 0.01) << "another frame, and the view did not change";
}

TEST(GuiSession, AFrameThatFailsToLoadShowsItsErrorInsteadOfThePreviousFrame) {
  const fs::path bad = orchard::testing::scratchDir("GuiSession") / "broken.pcd";
  std::ofstream(bad) << "# .PCD v0.7\nFIELDS x y z\nnot a cloud\n";
  MainWindow w(options({QString::fromStdString(orchardFile("a.pcd", 7)), QString::fromStdString(bad.string())}));
  ASSERT_TRUE(showAndRun(w));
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

namespace {

// Two frames with their ground truth beside them, as a dataset folder holds them.
QStringList annotatedFrames() {
  QStringList out;
  for (std::uint64_t seed : {11u, 12u}) {
    const fs::path path = orchard::testing::scratchDir("GuiSessionData") / ("plum_s" + std::to_string(seed) + ".pcd");
    orchard::OrchardSceneOptions o;
    o.seed = seed;
    o.camera.width = 640;
    o.camera.height = 360;
    orchard::SyntheticFrame f = orchard::renderOrchard(o);
    orchard::savePcd(f.cloud, path.string());
    orchard::saveFrameTruth(f.truth, orchard::sidecarPathFor(path.string()));
    out << QString::fromStdString(path.string());
  }
  return out;
}

// ORCHARD_GUI_SHOTS_WIDTH scales them (the README's are 1200 px wide:
// ORCHARD_GUI_SHOTS=resources/screenshots ORCHARD_GUI_SHOTS_WIDTH=1200).
void saveShot(const QImage& image, const QString& name) {
  const int width = qEnvironmentVariableIntValue("ORCHARD_GUI_SHOTS_WIDTH");
  const QImage out = width > 0 ? image.scaledToWidth(width, Qt::SmoothTransformation) : image;
  ASSERT_TRUE(out.save(shotDir() + "/" + name)) << (shotDir() + "/" + name).toStdString();
}

// The files a report lists as figures: each must exist and show something.
QStringList figuresOf(const QString& report) {
  QFile f(report);
  if (!f.open(QIODevice::ReadOnly)) return {};
  const QString html = QString::fromUtf8(f.readAll());
  QStringList out;
  static const QRegularExpression img(R"re(<img src="([^"]+)")re");
  for (auto it = img.globalMatch(html); it.hasNext();) out << QFileInfo(report).dir().filePath(it.next().captured(1));
  return out;
}

}  // namespace

// What a researcher does in one sitting, with keys and clicks on the real
// window: open a dataset, change T_O in its box, accept a detection as
// ground truth, save, sweep T_O, export a report twice, show it to an
// audience and come back. Three of the screenshots are the README's.
TEST(GuiSession, AResearchersSessionFromOpeningToDemoMode) {
  const QStringList frames = annotatedFrames();
  MainWindow w(options(frames));
  ASSERT_TRUE(showAndRun(w));
  // Keys reach shortcuts only in the active window (Xvfb has no window
  // manager to activate it).
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  QTest::qWait(500);
  auto& wb = dynamic_cast<TrunkWorkbench&>(w.activeWorkbench());
  EXPECT_GT(nonBlank(onScreen(wb.polarView())), 0.2);
  EXPECT_GT(nonBlank(onScreen(visible<CloudView>(w))), 0.2);
  saveShot(onScreen(&w), "session-open.png");

  // T_O, typed into its box.
  auto* tO = visible<QAbstractSpinBox>(w, "t_o");
  ASSERT_NE(tO, nullptr);
  const double before = wb.model()->params().real("t_o");
  tO->setFocus();
  QTest::keyClick(tO, Qt::Key_A, Qt::ControlModifier);
  QTest::keyClicks(tO, "150");
  {
    QSignalSpy done(&wb, &PipelineWorkbench::runFinished);
    QTest::keyClick(tO, Qt::Key_Return);
    ASSERT_TRUE(done.wait(30000));
  }
  EXPECT_NE(wb.model()->params().real("t_o"), before);
  EXPECT_DOUBLE_EQ(wb.model()->params().real("t_o"), 150);

  // Accept the first detection as a trunk: click its row, press G.
  DetectionTable* table = wb.table();
  ASSERT_GT(table->rowCount(), 0);
  auto* details = w.findChild<QDockWidget*>("Results");
  details->raise();
  QTest::qWait(100);
  QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, table->visualItemRect(table->item(0, 0)).center());
  const std::size_t trunks = wb.annotations()->truth().trunks.size();
  QTest::keyClick(&w, Qt::Key_G);
  EXPECT_EQ(wb.annotations()->truth().trunks.size(), trunks + 1);
  // Save (Ctrl+S): the sidecar has it, and the status bar says where.
  QTest::keyClick(&w, Qt::Key_S, Qt::ControlModifier);
  const std::string sidecar = orchard::sidecarPathFor(frames[0].toStdString());
  EXPECT_EQ(orchard::loadFrameTruth(sidecar).trunks.size(), trunks + 1);
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("saved")) << w.statusBar()->currentMessage().toStdString();

  // A sweep of T_O over both frames, started with its Run button.
  SweepPanel* sweep = wb.sweepPanel();
  auto* tabs = qobject_cast<QTabWidget*>(table->page()->parentWidget()->parentWidget());
  ASSERT_NE(tabs, nullptr);
  for (int i = 0; i < tabs->count(); ++i)
    if (tabs->tabText(i) == "Sweep") tabs->setCurrentIndex(i);
  ASSERT_TRUE(sweep->setKey("t_o"));
  sweep->setRange(50, 400, 50);
  QPushButton* run = nullptr;
  for (QPushButton* b : sweep->findChildren<QPushButton*>())
    if (b->text().contains("Run")) run = b;
  ASSERT_NE(run, nullptr);
  {
    QSignalSpy finished(sweep, &SweepPanel::sweepFinished);
    QTest::mouseClick(run, Qt::LeftButton);
    ASSERT_TRUE(finished.wait(120000)) << sweep->statusText().toStdString();
  }
  // Room for the sweep's charts, as a user drags the dock's edge.
  w.resizeDocks({details}, {520}, Qt::Vertical);
  QTest::qWait(300);
  EXPECT_GE(sweep->points().size(), 7u);
  saveShot(onScreen(&w), "session-sweep.png");

  // The report, twice into one folder: every figure shows something, and
  // the second report's files are its own.
  const QString dir = QString::fromStdString(orchard::testing::scratchDir("GuiSessionReports").string());
  const QString first = dir + "/first.html", second = dir + "/second.html";
  ASSERT_TRUE(wb.exportMetrics(first));
  const QStringList firstFigures = figuresOf(first);
  EXPECT_GE(firstFigures.size(), 5) << "polar, top-down, 3D and two sweep charts";
  QSet<QString> bytes;
  for (const QString& f : firstFigures) {
    QImage img(f);
    EXPECT_FALSE(img.isNull()) << f.toStdString();
    EXPECT_GT(nonBlank(img), 0.02) << f.toStdString() << " is blank";
  }
  ASSERT_TRUE(wb.exportMetrics(second));
  for (const QString& f : figuresOf(second)) EXPECT_FALSE(firstFigures.contains(f)) << f.toStdString();
  for (const QString& f : firstFigures) EXPECT_TRUE(QFileInfo::exists(f)) << f.toStdString();

  // Demo mode and back: the views fill the screen, then the layout returns.
  const QByteArray layout = w.saveState();
  QTest::keyClick(&w, Qt::Key_F11);
  QTest::qWait(1500);
  EXPECT_TRUE(w.demo()->active());
  EXPECT_GT(nonBlank(onScreen(wb.polarView())), 0.1);
  saveShot(onScreen(&w), "session-demo.png");
  QTest::keyClick(&w, Qt::Key_F11);
  QTest::qWait(800);
  EXPECT_FALSE(w.demo()->active());
  EXPECT_EQ(w.saveState(), layout);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
