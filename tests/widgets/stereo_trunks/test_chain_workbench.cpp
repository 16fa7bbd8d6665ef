// The stereo-trunks chain in the workbench: it runs on its rendered pair and
// finds trees, its views draw the left image with the trunk mask's outline,
// the disparity and the polar image (checked on the pixels); its one cache
// spans the chain (a T_O change re-runs only the selection, a matcher change
// everything from the disparity); the metrics tab scores the trunks and the
// disparity; and a pair opened in the window while the chain is shown stays
// in the chain.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <QTest>
#include <filesystem>

#include "common/frame_list.h"
#include "common/metrics_panel.h"
#include "common/param_model.h"
#include "common/workbench.h"
#include "registry/pipelines.h"
#include "stereo/disparity_view.h"
#include "stereo_trunks/chain_workbench.h"
#include "synth/stereo_orchard.h"
#include "test_temp.h"
#include "trunks/polar_view.h"
#include "window/main_window.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;

namespace {

void openDemo(ChainWorkbench& wb) {
  QSignalSpy done(&wb.runner(), &ChainRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(120000));
}

int acceptedTrees(const ChainSnapshot& s) {
  int n = 0;
  for (const auto& d : s.trunks->selection.detections) n += d.accepted;
  return n;
}

// Pixels of the widget's grab within `tolerance` of `colour` in every channel.
int pixelsNear(const QImage& shot, QColor colour, int tolerance) {
  int n = 0;
  for (int y = 0; y < shot.height(); ++y)
    for (int x = 0; x < shot.width(); ++x) {
      const QColor c = shot.pixelColor(x, y);
      n += std::abs(c.red() - colour.red()) <= tolerance && std::abs(c.green() - colour.green()) <= tolerance &&
           std::abs(c.blue() - colour.blue()) <= tolerance;
    }
  return n;
}

int distinctColours(const QImage& shot) {
  QSet<QRgb> seen;
  for (int y = 0; y < shot.height(); y += 3)
    for (int x = 0; x < shot.width(); x += 3) seen.insert(shot.pixel(x, y));
  return static_cast<int>(seen.size());
}

const ParamSpec& matcherSpec(ChainWorkbench& wb) { return wb.model()->params().spec("matcher"); }

int matcherIndex(ChainWorkbench& wb, const std::string& id) {
  const auto& c = matcherSpec(wb).choices;
  return static_cast<int>(std::find(c.begin(), c.end(), id) - c.begin());
}

}  // namespace

TEST(ChainWorkbench, EveryRegisteredPipelineHasOneWorkbenchInTheRegistrysOrder) {
  ensureApp();
  const auto all = makeWorkbenches();
  const auto& registered = pipelines();
  ASSERT_EQ(all.size(), registered.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i]->name().toStdString(), registered[i]->id());
  const auto chain = std::find_if(all.begin(), all.end(), [](const auto& w) { return w->name() == "stereo-trunks"; });
  ASSERT_NE(chain, all.end());
  std::size_t specs = 0;
  for (const auto& g : (*chain)->paramGroups()) specs += g.specs.size();
  EXPECT_EQ(specs, (*chain)->model()->params().specs().size());
}

TEST(ChainWorkbench, FindsTreesOnItsRenderedPairAndDrawsEveryViewOnThePixels) {
  ensureApp();
  ChainWorkbench wb;
  wb.mainView()->resize(1200, 900);
  wb.mainView()->show();
  openDemo(wb);
  const ChainSnapshotPtr s = wb.lastSnapshot();
  ASSERT_TRUE(s);
  EXPECT_GE(acceptedTrees(*s), 2);
  EXPECT_GT(s->trunks->cloud->countFinite(), 10000u);
  ASSERT_FALSE(s->disparity.empty());
  EXPECT_EQ(s->disparity.size(), s->input->left.size());

  // The left image carries the truth mask's outline in blue.
  QTest::qWait(20);
  EXPECT_GT(pixelsNear(wb.imageView()->grab().toImage(), QColor(0, 120, 255), 30), 100);
  // The disparity is drawn as a colour map, not a flat placeholder.
  EXPECT_GT(distinctColours(wb.disparityView()->grab().toImage()), 50);
  // The error map differs from the disparity on the same pixels.
  const QImage plain = wb.disparityView()->grab().toImage();
  wb.disparityView()->setShowError(true);
  EXPECT_NE(wb.disparityView()->grab().toImage(), plain);
  // The polar view shows the image and its detections.
  EXPECT_GT(distinctColours(wb.polarView()->grab().toImage()), 20);
}

TEST(ChainWorkbench, OneCacheSpansTheChain) {
  ensureApp();
  ChainWorkbench wb;
  openDemo(wb);
  const int before = wb.runner().workerRunsCompleted();
  QSignalSpy done(&wb.runner(), &ChainRunner::finished);

  // T_O: only the trunk selection re-runs; the disparity is the same buffer's content.
  const cv::Mat disparity = wb.lastSnapshot()->disparity.clone();
  ASSERT_TRUE(wb.model()->set("t_o", 1e5));
  ASSERT_TRUE(done.wait(60000));
  const RunReport& r = wb.lastSnapshot()->report;
  ASSERT_GE(r.firstRecomputed, 0);
  EXPECT_EQ(r.stages[static_cast<std::size_t>(r.firstRecomputed)].id, "selection");
  EXPECT_EQ(acceptedTrees(*wb.lastSnapshot()), 0);  // nothing passes a huge T_O
  EXPECT_EQ(cv::countNonZero(wb.lastSnapshot()->disparity != disparity), 0);

  // The matcher: everything from the disparity.
  const int bm = matcherIndex(wb, "bm");
  ASSERT_LT(bm, static_cast<int>(matcherSpec(wb).choices.size()));
  const int other = wb.lastSnapshot()->matcher == "bm" ? matcherIndex(wb, "sgbm") : bm;
  ASSERT_TRUE(wb.model()->set("matcher", other));
  ASSERT_TRUE(done.wait(120000));
  const RunReport& m = wb.lastSnapshot()->report;
  EXPECT_EQ(m.firstRecomputed, 0);
  EXPECT_EQ(m.stages.front().id, "disparity");
  EXPECT_EQ(wb.lastSnapshot()->matcher, matcherSpec(wb).choices[static_cast<std::size_t>(other)]);
  EXPECT_EQ(wb.runner().workerRunsCompleted(), before + 2);
}

TEST(ChainWorkbench, TheMetricsScoreTheTrunksAndTheDisparity) {
  ensureApp();
  ChainWorkbench wb;
  openDemo(wb);
  MetricsPanel& m = *wb.metricsPanel();
  ASSERT_GT(m.rowCount(MetricsPanel::Section::Frame), 0);
  bool sawRecall = false, sawBad2 = false;
  for (int r = 0; r < m.rowCount(MetricsPanel::Section::Frame); ++r) {
    const QString recall = m.cellText(MetricsPanel::Section::Frame, r, "recall");
    const QString bad2 = m.cellText(MetricsPanel::Section::Frame, r, "bad2");
    sawRecall = sawRecall || recall.contains("%");
    sawBad2 = sawBad2 || bad2.contains("%");
  }
  EXPECT_TRUE(sawRecall);
  EXPECT_TRUE(sawBad2);
}

TEST(ChainWorkbench, DemoTicksWalkTheMatchers) {
  ensureApp();
  ChainWorkbench wb;
  openDemo(wb);
  wb.setDemoMode(true);
  QSignalSpy done(&wb.runner(), &ChainRunner::finished);
  std::set<std::string> seen{wb.lastSnapshot()->matcher};
  for (int i = 0; i < 2; ++i) {
    wb.demoTick();
    ASSERT_TRUE(done.wait(120000));
    seen.insert(wb.lastSnapshot()->matcher);
  }
  EXPECT_GE(seen.size(), 3u);
  wb.setDemoMode(false);
}

// In the window: a rendered orchard pair written to disk opens in the stereo
// workbench from the trunks, and stays in the chain when the chain is shown.
TEST(ChainWorkbench, APairOpenedWhileTheChainIsShownStaysThere) {
  ensureApp();
  namespace fs = std::filesystem;
  const fs::path dir = orchard::testing::scratchDir("ChainWorkbenchOpen");
  OrchardSceneOptions o;
  o.seed = 4;
  o.camera.width = 480;
  o.camera.height = 270;
  const std::string left = writeStereoOrchard(renderStereoOrchard(o, StereoRig::zed()), (dir / "pair").string());
  MainWindow::Options opts;
  opts.files = {QString::fromStdString(left)};
  opts.restoreLayout = false;
  MainWindow w(opts);
  w.resize(1400, 900);
  w.show();
  QTRY_COMPARE_WITH_TIMEOUT(w.activeWorkbench().name(), QString("stereo"), 30000);

  // Shown, the chain is given the open pair.
  w.activatePipeline("stereo-trunks");
  auto& chain = dynamic_cast<ChainWorkbench&>(w.activeWorkbench());
  const auto ranOnThePair = [&] { return chain.lastSnapshot() && fs::weakly_canonical(chain.lastSnapshot()->input->files.left) == fs::weakly_canonical(left); };
  QTRY_VERIFY_WITH_TIMEOUT(ranOnThePair(), 120000);
  // Opened again (its file rewritten), it stays in the chain.
  QSignalSpy done(&chain.runner(), &ChainRunner::finished);
  w.frames()->openPath(QString::fromStdString(left));
  ASSERT_TRUE(done.wait(120000));
  EXPECT_TRUE(ranOnThePair());
  EXPECT_EQ(w.activeWorkbench().name(), "stereo-trunks");
  EXPECT_GE(acceptedTrees(*chain.lastSnapshot()), 1);
}
