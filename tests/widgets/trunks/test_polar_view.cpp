// The polar view draws what the core produced: one coin path per coin of the
// shown level, one square per candidate; clicking a square names it.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QApplication>
#include <QSignalSpy>
#include <QElapsedTimer>
#include <QTest>

#include "framework/cloud.h"
#include "trunks/pipeline_runner.h"
#include "trunks/coin_player.h"
#include "trunks/polar_view.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::PolarView;
using orchard::gui::TrunkSnapshotPtr;

namespace {

using orchard::gui::testing::ensureApp;

struct Scene {
  SyntheticFrame synth;
  TrunkSnapshotPtr snapshot;
};

// One synchronous run on a small frame, shared by the tests.
const Scene& scene() {
  static const Scene s = [] {
    OrchardSceneOptions o;
    o.seed = 5;
    o.camera.width = 320;
    o.camera.height = 180;
    Scene out;
    out.synth = renderOrchard(o);
    trunks::TrunkFrame frame;
    frame.setCloud(std::make_shared<const PointCloud>(out.synth.cloud));
    const ParamSet params = trunks::trunkPipeline().defaultParams();
    trunks::trunkPipeline().run(params, frame);
    out.snapshot = gui::TrunkFrameSnapshot::of(frame, params, 1);
    return out;
  }();
  return s;
}

class PolarViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    view = std::make_unique<PolarView>();
    view->resize(900, 700);
    view->setSnapshot(scene().snapshot);
  }
  std::unique_ptr<PolarView> view;
};

}  // namespace

TEST_F(PolarViewTest, DrawsOneCoinPathPerCoinOfTheShownLevel) {
  const auto& snap = *scene().snapshot;
  ASSERT_EQ(view->levelCount(), static_cast<int>(snap.polar.size()));
  std::size_t total = 0;
  for (int l = 0; l < view->levelCount(); ++l) {
    SCOPED_TRACE(l);
    view->showLevel(l);
    const int coins = static_cast<int>(snap.concavity[static_cast<std::size_t>(l)].coins.size());
    EXPECT_EQ(view->coinCount(), coins);
    EXPECT_EQ(view->coinPathCount(), coins);
    total += static_cast<std::size_t>(coins);
  }
  EXPECT_GT(total, 0u);
  view->showDensity();
  EXPECT_EQ(view->coinPathCount(), 0);  // coins belong to the polar images
  EXPECT_EQ(view->detectionCount(), static_cast<int>(snap.selection.detections.size()));
}

TEST_F(PolarViewTest, StepsThroughCoinsAndDescribesTheirEvents) {
  view->showLevel(0);
  const auto& coins = scene().snapshot->concavity.front().coins;
  ASSERT_GT(coins.size(), 3u);
  view->setVisibleCoinCount(3);
  EXPECT_EQ(view->coinPathCount(), 3);
  view->setVisibleCoinCount(-1);
  EXPECT_EQ(view->coinPathCount(), static_cast<int>(coins.size()));
  // A stuck coin's tooltip names its events, ending with "stuck".
  for (std::size_t i = 0; i < coins.size(); ++i)
    if (coins[i].stuck()) {
      const QString tip = view->coinToolTip(static_cast<int>(i));
      EXPECT_TRUE(tip.contains("start")) << tip.toStdString();
      EXPECT_TRUE(tip.contains("stuck")) << tip.toStdString();
      break;
    }
}

// The coin player: play from nothing to all in about a level's time at the
// chosen speed, pause and resume where it was, step, stop (Esc) shows all.
TEST_F(PolarViewTest, CoinPlayerPlaysPausesStepsAndStops) {
  view->showLevel(0);
  const int total = view->coinCount();
  ASSERT_GT(total, 10);
  view->show();  // keys reach a shown view
  ASSERT_TRUE(QTest::qWaitForWindowExposed(view.get()));
  orchard::gui::CoinPlayer player(view.get());
  player.setSpeed(8);  // a level in 1 s
  EXPECT_DOUBLE_EQ(player.levelMs(), 1000);
  QElapsedTimer clock;
  clock.start();
  player.play();
  EXPECT_EQ(view->coinPathCount(), 0);
  QTest::qWait(300);
  player.pause();
  const int paused = view->coinPathCount();
  EXPECT_GT(paused, 0);
  EXPECT_LT(paused, total);
  EXPECT_TRUE(player.paused());
  QTest::qWait(200);
  EXPECT_EQ(view->coinPathCount(), paused) << "a paused animation moved on";
  // Space in the view resumes; the level then finishes.
  QTest::keyClick(view.get(), Qt::Key_Space);
  EXPECT_TRUE(player.playing());
  for (int i = 0; i < 400 && player.playing(); ++i) QTest::qWait(10);
  EXPECT_FALSE(player.playing());
  EXPECT_EQ(view->coinPathCount(), total);
  EXPECT_LT(clock.elapsed(), 4000) << "8x should take about 1.2 s here";
  // Step: one coin more each time, playing stops.
  player.play();
  QTest::qWait(100);
  const int before = view->visibleCoinCount();
  player.step();
  EXPECT_FALSE(player.playing());
  EXPECT_EQ(view->visibleCoinCount(), before + 1);
  // Esc in the view stops and shows every coin.
  player.play();
  QTest::keyClick(view.get(), Qt::Key_Escape);
  EXPECT_FALSE(player.playing());
  EXPECT_FALSE(player.paused());
  EXPECT_EQ(view->coinPathCount(), total);
  // At 1x (demo mode) a level takes the eight seconds of one demo frame.
  player.setSpeed(1);
  EXPECT_DOUBLE_EQ(player.levelMs(), orchard::gui::CoinPlayer::kLevelSeconds * 1000);
}

TEST_F(PolarViewTest, ClickingACandidateSquareEmitsItsIndex) {
  view->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(view.get()));
  view->showLevel(view->levelCount() - 1);
  const auto& dets = scene().snapshot->selection.detections;
  ASSERT_FALSE(dets.empty());
  ASSERT_EQ(view->detectionCount(), static_cast<int>(dets.size()));
  // A square whose centre no other square covers, so the click is unambiguous.
  const int kO = static_cast<int>(scene().snapshot->params.integer("k_o"));
  int target = -1;
  for (std::size_t i = 0; i < dets.size() && target < 0; ++i) {
    bool alone = true;
    for (std::size_t j = 0; j < dets.size(); ++j)
      if (j != i && std::abs(dets[j].row - dets[i].row) <= kO && std::abs(dets[j].col - dets[i].col) <= kO)
        alone = false;
    if (alone) target = static_cast<int>(i);
  }
  ASSERT_GE(target, 0);
  view->centerOn(view->detectionCentre(target));
  QSignalSpy selected(view.get(), &PolarView::detectionSelected);
  const QPoint at = view->mapFromScene(view->detectionCentre(target));
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, at);
  ASSERT_EQ(selected.count(), 1);
  EXPECT_EQ(selected.at(0).at(0).toInt(), target);
  EXPECT_EQ(view->highlightedDetection(), target);

  // Linked selection from outside highlights without echoing back.
  selected.clear();
  const int other = target == 0 && dets.size() > 1 ? 1 : 0;
  view->highlightDetection(other);
  EXPECT_EQ(view->highlightedDetection(), other);
  EXPECT_EQ(selected.count(), 0);

  // Clicking the background (the margin left of column 0) clears the selection.
  view->centerOn(QPointF(0, 0));
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, view->mapFromScene(QPointF(-1.5, -1.5)));
  ASSERT_EQ(selected.count(), 1);
  EXPECT_EQ(selected.at(0).at(0).toInt(), -1);
}

TEST_F(PolarViewTest, LayersAndGroundTruthToggleWithoutRebuildingTheCoins) {
  view->showLevel(0);
  const int coins = view->coinPathCount();
  view->setGroundTruth(scene().synth.truth);
  view->setLayerVisible(PolarView::RangeLines, false);
  view->setLayerVisible(PolarView::CoinExplore, false);
  EXPECT_FALSE(view->layerVisible(PolarView::CoinExplore));
  EXPECT_EQ(view->coinPathCount(), coins);  // event layers change the colours drawn, not the paths
  const double before = view->transform().m11();
  view->zoomBy(4);
  EXPECT_NEAR(view->transform().m11(), 4 * before, 1e-9 * before);
  // A new run at the same geometry keeps the user's zoom.
  view->setSnapshot(scene().snapshot);
  EXPECT_NEAR(view->transform().m11(), 4 * before, 1e-9 * before);
}

namespace {
QColor qcolor(trunks::Rgb c) { return QColor(c.r, c.g, c.b); }

// Pixels of the grabbed view in a colour (exactly: the squares are drawn
// unblended in it) within the candidate squares' boxes, a pixel around each.
int pixelsInSquares(PolarView& view, const std::vector<trunks::TrunkDetection>& dets, int kO, const QColor& colour) {
  const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int i = 0; i < static_cast<int>(dets.size()); ++i) {
    const QPointF c = view.detectionCentre(i);
    const QRect box = view.mapFromScene(QRectF(c.x() - kO / 2.0, c.y() - kO / 2.0, kO, kO)).boundingRect().adjusted(-1, -1, 1, 1);
    for (int y = std::max(0, box.top()); y <= std::min(img.height() - 1, box.bottom()); ++y)
      for (int x = std::max(0, box.left()); x <= std::min(img.width() - 1, box.right()); ++x)
        n += QColor(img.pixel(x, y)).rgb() == colour.rgb();
  }
  return n;
}
}  // namespace

// Issue 12: a stage 6 change (T_O) redraws the candidate squares only; the
// image and the coins stay, and what is on screen follows: the accepted
// squares' green goes when T_O rejects them all, and comes back. A change
// upstream (stage 4) rebuilds.
TEST_F(PolarViewTest, AThresholdChangeRedrawsOnlyTheCandidateSquares) {
  trunks::TrunkFrame frame;
  frame.setCloud(std::make_shared<const PointCloud>(scene().synth.cloud));
  ParamSet params = trunks::trunkPipeline().defaultParams();
  const auto snapshotAfter = [&](std::uint64_t generation) {
    trunks::trunkPipeline().run(params, frame);
    return gui::TrunkFrameSnapshot::of(frame, params, generation);
  };
  const TrunkSnapshotPtr accepting = snapshotAfter(1);
  std::size_t accepted = 0;
  for (const auto& d : accepting->selection.detections) accepted += d.accepted;
  ASSERT_GT(accepted, 0u);
  view->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(view.get()));
  view->setSnapshot(accepting);
  view->showLevel(view->levelCount() - 1);
  const QColor green = qcolor(trunks::kAcceptedColour), red = qcolor(trunks::kRejectedColour);
  const int kO = static_cast<int>(params.integer("k_o"));
  const int greenBefore = pixelsInSquares(*view, accepting->selection.detections, kO, green);
  EXPECT_GT(greenBefore, 0);
  const int rebuilds = view->rebuilds(), redraws = view->candidateRedraws(), coins = view->coinPathCount();

  params.set("t_o", 99000);  // every candidate rejected
  const TrunkSnapshotPtr rejecting = snapshotAfter(2);
  view->setSnapshot(rejecting);
  EXPECT_EQ(view->rebuilds(), rebuilds) << "the image and the coins were rebuilt";
  EXPECT_EQ(view->candidateRedraws(), redraws + 1);
  EXPECT_EQ(view->coinPathCount(), coins);
  EXPECT_EQ(view->detectionCount(), static_cast<int>(rejecting->selection.detections.size()));
  EXPECT_EQ(pixelsInSquares(*view, rejecting->selection.detections, kO, green), 0) << "an accepted square is still drawn";
  EXPECT_GT(pixelsInSquares(*view, rejecting->selection.detections, kO, red), 0);

  params.set("t_o", trunks::SelectionParams{}.tO);
  view->setSnapshot(snapshotAfter(3));
  EXPECT_EQ(view->rebuilds(), rebuilds);
  EXPECT_EQ(pixelsInSquares(*view, accepting->selection.detections, kO, green), greenBefore);

  params.set("hole_angle", 0.0);  // stage 4: new images
  view->setSnapshot(snapshotAfter(4));
  EXPECT_EQ(view->rebuilds(), rebuilds + 1);
}

// The view says what it shows: the image's name, one legend entry per
// visible layer in its Fig. 5 colour, and scales that follow the zoom.
TEST_F(PolarViewTest, TheLegendNamesTheImageItsVisibleLayersAndTheScale) {
  view->showLevel(0);
  orchard::gui::ViewLegend l = view->legend();
  EXPECT_TRUE(l.title.startsWith("I_1 of")) << l.title.toStdString();
  const auto has = [&](const QString& text) {
    for (const auto& e : l.entries)
      if (e.text == text) return true;
    return false;
  };
  EXPECT_TRUE(has("coin start"));
  EXPECT_TRUE(has("stuck (final)"));
  for (const auto& e : l.entries) {
    if (e.text == "coin start") {
      EXPECT_EQ(e.colour, QColor(orchard::trunks::coinEventColour(orchard::trunks::CoinEvent::Start).r,
                                 orchard::trunks::coinEventColour(orchard::trunks::CoinEvent::Start).g,
                                 orchard::trunks::coinEventColour(orchard::trunks::CoinEvent::Start).b));
    }
  }
  view->setLayerVisible(PolarView::CoinExplore, false);
  l = view->legend();
  EXPECT_FALSE(has("exploration")) << "a hidden layer is not in the legend";
  view->showDensity();
  EXPECT_TRUE(view->legend().title.startsWith("M_D")) << view->legend().title.toStdString();
  ASSERT_EQ(view->legend().scales.size(), 2u);
  const double before = view->legend().scales[0].pixelsPerUnit;
  view->zoomBy(2);
  EXPECT_NEAR(view->legend().scales[0].pixelsPerUnit, 2 * before, 1e-9 * before);
  // The bar is a round length near 100 screen pixels.
  EXPECT_DOUBLE_EQ(orchard::gui::niceScaleLength(40), 2);    // 2 m = 80 px
  EXPECT_DOUBLE_EQ(orchard::gui::niceScaleLength(1000), 0.1);
  EXPECT_DOUBLE_EQ(orchard::gui::niceScaleLength(7), 10);
}
