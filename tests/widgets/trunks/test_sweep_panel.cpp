// The sweep panel: a sweep in the background gives the core's points, with
// progress to 100 %; Cancel stops it early; the best value is one click away;
// the range follows the parameter's spec; charts save as PNG.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "widgets/test_scenes.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QImage>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QXYSeries>

#include "framework/cloud.h"
#include "common/sweep_panel.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"
#include "registry/pipelines.h"
#include "trunks/trunk_interface.h"
#include "trunks/trunk_sweep.h"

using namespace orchard;
using orchard::gui::SweepPanel;

namespace {

using orchard::gui::testing::ensureApp;

constexpr int kTimeoutMs = 180000;

const std::vector<trunks::TrunkBatchInput>& dataset() { return orchard::gui::testing::smallDataset(); }

class SweepPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    params = trunks::trunkPipeline().defaultParams();
    panel = std::make_unique<SweepPanel>(pipelineById("trunks"));
    panel->resize(1000, 700);
    panel->setInputs(*trunks::trunkFrameSet(dataset()));
    panel->setParams(params);
    panel->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(panel.get()));
  }
  // Sweeps t_o over 100:300:100 (beyond ~500 these frames have no detection left) by clicking Run, to
  // completion.
  void sweepTo() {
    ASSERT_TRUE(panel->setKey("t_o"));
    panel->setRange(100, 300, 100);
    QSignalSpy finished(panel.get(), &SweepPanel::sweepFinished);
    QTest::mouseClick(panel->runButton(), Qt::LeftButton);
    EXPECT_TRUE(panel->running());
    EXPECT_FALSE(panel->runButton()->isEnabled());
    ASSERT_TRUE(finished.wait(kTimeoutMs)) << panel->statusText().toStdString();
  }
  ParamSet params;
  std::unique_ptr<SweepPanel> panel;
};

}  // namespace

TEST_F(SweepPanelTest, ASweepRunsToCompletionAndGivesTheCoresPoints) {
  QSignalSpy progress(panel.get(), &SweepPanel::progressChanged);
  sweepTo();
  EXPECT_FALSE(panel->running());
  EXPECT_TRUE(panel->runButton()->isEnabled());
  EXPECT_EQ(panel->progressBar()->value(), panel->progressBar()->maximum());
  ASSERT_FALSE(progress.isEmpty());
  EXPECT_EQ(progress.last().at(0).toInt(), progress.last().at(1).toInt());  // 100 %
  EXPECT_EQ(progress.last().at(1).toInt(), 3 * 2);                          // values x frames

  const auto core = trunks::sweepTrunks(dataset(), params, "t_o", {100, 300, 100}, {});
  const auto& points = panel->points();
  ASSERT_EQ(points.size(), core.size());
  ASSERT_EQ(points.size(), 3u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_DOUBLE_EQ(points[i].value, core[i].value);
    const auto& a = std::any_cast<const TrunkEvaluation&>(points[i].evaluation).bands;
    const auto& b = core[i].evaluation.bands;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].truePositives, b[k].truePositives);
      EXPECT_EQ(a[k].detections, b[k].detections);
      EXPECT_EQ(a[k].matchedTruths, b[k].matchedTruths);
      EXPECT_EQ(a[k].truths, b[k].truths);
    }
  }
  EXPECT_EQ(panel->sweptKey(), "t_o");
  EXPECT_EQ(panel->bestIndex(), trunks::bestSweepPoint(core));
  EXPECT_EQ(panel->csv().toStdString(), trunks::sweepCsv("t_o", core));

  // The charts hold one point per value (Total PR curve; precision vs value).
  auto seriesNamed = [](QChartView* v, const QString& name) -> QXYSeries* {
    for (QAbstractSeries* s : v->chart()->series())
      if (s->name() == name) return qobject_cast<QXYSeries*>(s);
    return nullptr;
  };
  QXYSeries* pr = seriesNamed(panel->prChartView(), "Total");
  ASSERT_NE(pr, nullptr);
  EXPECT_EQ(pr->count(), 3);
  ASSERT_NE(seriesNamed(panel->prChartView(), "0-5 m"), nullptr);
  QXYSeries* precision = seriesNamed(panel->metricChartView(), "precision");
  ASSERT_NE(precision, nullptr);
  EXPECT_EQ(precision->count(), 3);
  EXPECT_DOUBLE_EQ(precision->at(1).x(), 200);
  QXYSeries* best = seriesNamed(panel->metricChartView(), "best F1");
  ASSERT_NE(best, nullptr);
  ASSERT_EQ(best->count(), 1);
  EXPECT_DOUBLE_EQ(best->at(0).x(), core[static_cast<std::size_t>(panel->bestIndex())].value);

  // PNGs for the metrics report: two non-blank images.
  QTemporaryDir dir;
  const QStringList files = panel->saveCharts(dir.filePath("plots"));
  ASSERT_EQ(files.size(), 2);
  for (const QString& f : files) {
    SCOPED_TRACE(f.toStdString());
    const QImage img(f);
    ASSERT_FALSE(img.isNull());
    EXPECT_EQ(img.size(), QSize(900, 560));
    int dark = 0;  // axis labels, lines: the chart was laid out and drawn
    for (int y = 0; y < img.height(); y += 3)
      for (int x = 0; x < img.width(); x += 3) dark += qGray(img.pixel(x, y)) < 128;
    EXPECT_GT(dark, 100);
  }
}

TEST_F(SweepPanelTest, UseBestValueAppliesTheBestPointOfTheSweptKey) {
  sweepTo();
  ASSERT_GE(panel->bestIndex(), 0);
  EXPECT_TRUE(panel->bestButton()->isEnabled());
  panel->setKey("k_o");  // the combo moved on: the button still applies the swept key
  QSignalSpy apply(panel.get(), &SweepPanel::applyValue);
  QTest::mouseClick(panel->bestButton(), Qt::LeftButton);
  ASSERT_EQ(apply.count(), 1);
  EXPECT_EQ(apply.at(0).at(0).toString(), "t_o");
  EXPECT_DOUBLE_EQ(apply.at(0).at(1).toDouble(),
                   panel->points()[static_cast<std::size_t>(panel->bestIndex())].value);
}

TEST_F(SweepPanelTest, CancelStopsASweepEarly) {
  // Every seed re-runs the whole pipeline: slow enough to cancel mid-way.
  ASSERT_TRUE(panel->setKey("seed"));
  panel->setRange(1, 40, 1);
  QSignalSpy progress(panel.get(), &SweepPanel::progressChanged);
  QSignalSpy cancelled(panel.get(), &SweepPanel::sweepCancelled);
  QSignalSpy finished(panel.get(), &SweepPanel::sweepFinished);
  ASSERT_TRUE(panel->start());
  EXPECT_FALSE(panel->start()) << "a second sweep must not start while one runs";
  ASSERT_TRUE(progress.wait(kTimeoutMs));
  QTest::mouseClick(panel->cancelButton(), Qt::LeftButton);
  ASSERT_TRUE(cancelled.wait(kTimeoutMs));
  EXPECT_EQ(finished.count(), 0);
  EXPECT_FALSE(panel->running());
  EXPECT_LT(panel->progressBar()->value(), panel->progressBar()->maximum());
  EXPECT_TRUE(panel->points().empty());
  EXPECT_TRUE(panel->statusText().contains("cancelled")) << panel->statusText().toStdString();
  // The panel is usable again.
  sweepTo();
  EXPECT_EQ(panel->points().size(), 3u);
}

TEST_F(SweepPanelTest, TheRangeFollowsTheParametersSpec) {
  // Only numeric parameters can be swept.
  QComboBox* keys = panel->keyCombo();
  for (int i = 0; i < keys->count(); ++i) {
    const auto& spec = params.spec(keys->itemData(i).toString().toStdString());
    EXPECT_TRUE(spec.type == ParamType::Int || spec.type == ParamType::Real) << spec.key;
  }
  EXPECT_EQ(keys->findData("fov_wall"), -1);
  EXPECT_EQ(keys->findData("position"), -1);
  EXPECT_EQ(panel->key(), "t_o");
  EXPECT_TRUE(keys->currentText().contains("T_O")) << keys->currentText().toStdString();
  const auto& spec = params.spec("mu_n");
  ASSERT_TRUE(panel->setKey("mu_n"));
  EXPECT_DOUBLE_EQ(panel->from(), spec.minValue);
  EXPECT_DOUBLE_EQ(panel->to(), spec.maxValue);
  panel->setRange(-5, 1e9, 0);
  EXPECT_DOUBLE_EQ(panel->from(), spec.minValue);
  EXPECT_DOUBLE_EQ(panel->to(), spec.maxValue);
  EXPECT_GE(panel->step(), spec.step);
  EXPECT_FALSE(panel->setKey("input_frame"));
  // from > to is refused with a message, nothing runs.
  panel->setRange(0.5, 0.1, 0.1);
  EXPECT_FALSE(panel->start());
  EXPECT_FALSE(panel->running());
}

TEST_F(SweepPanelTest, ASweepWithoutGroundTruthFailsWithAMessage) {
  auto inputs = dataset();
  for (auto& in : inputs) in.truth.reset();
  panel->setInputs(*trunks::trunkFrameSet(inputs));
  ASSERT_TRUE(panel->setKey("t_o"));
  panel->setRange(100, 200, 100);
  QSignalSpy failed(panel.get(), &SweepPanel::sweepFailed);
  ASSERT_TRUE(panel->start());
  ASSERT_TRUE(failed.wait(kTimeoutMs));
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("ground truth"));
  EXPECT_FALSE(panel->running());
  EXPECT_TRUE(panel->statusText().contains("ground truth"));
  EXPECT_TRUE(panel->saveCharts(QDir::tempPath()).isEmpty()) << "no points, no plots";
}
