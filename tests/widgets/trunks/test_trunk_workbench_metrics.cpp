// The trunk workbench's live scoring, wired: the frame and dataset metrics
// follow parameter changes (with better/worse against the previous set),
// annotation edits re-score without moving the baseline, a sweep's best value
// applies as a parameter change, and the metrics report carries it all.
#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include "widgets/test_app.h"

#include <QAction>
#include <QFile>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "common/annotation_document.h"
#include "common/dataset_scorer.h"
#include "io/cloud_io.h"
#include "common/metrics_panel.h"
#include "common/param_model.h"
#include "common/sweep_panel.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_workbench.h"
#include "cli_run.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;
using Section = MetricsPanel::Section;

namespace {

QStringList writeDataset(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  QStringList paths;
  for (int seed : {2, 3}) {
    OrchardSceneOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.camera.width = 640;
    o.camera.height = 360;
    const SyntheticFrame f = renderOrchard(o);
    const std::string cloud = (dir / ("frame" + std::to_string(seed) + ".pcd")).string();
    saveCloud(f.cloud, cloud);
    saveFrameTruth(f.truth, sidecarPathFor(cloud));
    paths << QString::fromStdString(cloud);
  }
  return paths;
}

void openFrame(TrunkWorkbench& wb, const QString& path) {
  QSignalSpy done(&wb.runner(), &TrunkRunner::finished);
  LoadedFrame f;
  f.path = path;
  f.cloud = std::make_shared<const PointCloud>(loadCloud(path.toStdString()));
  f.truthPath = QString::fromStdString(sidecarPathFor(path.toStdString()));
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
}

}  // namespace

TEST(TrunkWorkbenchMetrics, FrameAndDatasetMetricsFollowParameterChanges) {
  ensureApp();
  const QStringList paths = writeDataset("wb_metrics");
  TrunkWorkbench wb;
  QSignalSpy scored(wb.scorer(), &DatasetScorer::scored);
  openFrame(wb, paths[0]);
  wb.setFrames(paths);
  ASSERT_TRUE(scored.wait(60000));
  MetricsPanel* m = wb.metricsPanel();
  const int total = m->rowCount(Section::Dataset) - 1;
  ASSERT_GE(total, 1);
  const QString datasetRecall = m->cellText(Section::Dataset, total, QStringLiteral("recall"));
  const QString frameRecall = m->cellText(Section::Frame, total, QStringLiteral("recall"));
  EXPECT_FALSE(datasetRecall.isEmpty());
  EXPECT_NE(m->summaryText(Section::Dataset).indexOf("2"), -1) << m->summaryText(Section::Dataset).toStdString();

  // Waiting for the state, not for QSignalSpy::wait: under load a run and
  // its scoring can both finish before the test starts waiting, and wait()
  // only sees signals emitted after it is called.
  const auto eventually = [](const std::function<bool()>& done) { return QTest::qWaitFor(done, 60000); };
  const auto datasetCell = [&] { return m->cellText(Section::Dataset, total, QStringLiteral("recall")); };
  const auto frameCell = [&] { return m->cellText(Section::Frame, total, QStringLiteral("recall")); };

  // A much higher T_O accepts fewer trees: recall falls, marked worse.
  ASSERT_TRUE(wb.model()->set("t_o", 2500));
  ASSERT_TRUE(eventually([&] { return datasetCell() != datasetRecall && frameCell() != frameRecall; }));
  EXPECT_EQ(m->trend(Section::Dataset, total, QStringLiteral("recall")), MetricsPanel::Trend::Worse);
  EXPECT_EQ(m->trend(Section::Frame, total, QStringLiteral("recall")), MetricsPanel::Trend::Worse);

  // An annotation edit re-scores but keeps comparing with the previous
  // parameter set: the trend stays "worse", not "same".
  const int before = scored.count();
  ASSERT_TRUE(wb.annotations()->addTrunk(30.0, 0.0, 0.2));  // beyond range: only counts as a truth
  ASSERT_TRUE(eventually([&] { return scored.count() > before; }));
  EXPECT_EQ(m->trend(Section::Dataset, total, QStringLiteral("recall")), MetricsPanel::Trend::Worse);

  // Undo of the parameter brings the old values back, marked better.
  wb.undoStack()->undo();  // the annotation
  wb.undoStack()->undo();  // t_o
  const QString recallValue = datasetRecall.left(datasetRecall.indexOf(' '));
  ASSERT_TRUE(eventually([&] { return datasetCell().left(datasetRecall.indexOf(' ')) == recallValue; }))
      << datasetCell().toStdString();
  ASSERT_TRUE(eventually([&] {
    return m->trend(Section::Dataset, total, QStringLiteral("recall")) == MetricsPanel::Trend::Better;
  }));
}

TEST(TrunkWorkbenchMetrics, SweepBestValueAppliesAndTheReportCarriesPlotsAndDataset) {
  ensureApp();
  const QStringList paths = writeDataset("wb_sweep");
  TrunkWorkbench wb;
  QSignalSpy scored(wb.scorer(), &DatasetScorer::scored);
  openFrame(wb, paths[0]);
  wb.setFrames(paths);
  ASSERT_TRUE(scored.wait(60000));
  SweepPanel* sweep = wb.sweepPanel();
  ASSERT_TRUE(sweep->setKey("t_o"));
  sweep->setRange(100, 900, 200);
  QSignalSpy finished(sweep, &SweepPanel::sweepFinished);
  ASSERT_TRUE(sweep->start());
  ASSERT_TRUE(finished.wait(120000));
  ASSERT_EQ(sweep->points().size(), 5u);
  ASSERT_GE(sweep->bestIndex(), 0);
  const double best = sweep->points()[static_cast<std::size_t>(sweep->bestIndex())].value;
  emit sweep->applyValue("t_o", best);  // what "Use best value" sends
  EXPECT_DOUBLE_EQ(wb.model()->value("t_o"), best);
  EXPECT_TRUE(wb.undoStack()->canUndo());

  const QString report = QString::fromStdString((fs::path(::testing::TempDir()) / "wb_sweep_report.html").string());
  scored.wait(60000);  // the re-score at the applied value
  ASSERT_TRUE(wb.exportMetrics(report));
  QFile f(report);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(f.readAll());
  EXPECT_TRUE(html.contains("frame2.pcd") && html.contains("frame3.pcd")) << "per-frame tables of the dataset";
  EXPECT_TRUE(html.contains("sweep_t_o")) << "sweep plots linked";
  EXPECT_TRUE(html.contains("wb_sweep_report_polar.png"));
  EXPECT_TRUE(html.contains("Provenance"));
  EXPECT_TRUE(QFile::exists(QString::fromStdString((fs::path(::testing::TempDir()) / "wb_sweep_report_polar.png").string())));
}

// A frame without ground truth is run but not scored, even while it is the
// open frame (whose annotations the workbench passes to the scorer): the
// dataset is the annotated frame's alone, as `orchardlab-cli eval` has it
// ("1 of 2 frames annotated"). Editing it makes it annotated.
TEST(TrunkWorkbenchMetrics, TheOpenFrameWithoutGroundTruthIsNotCounted) {
  ensureApp();
  const QStringList paths = writeDataset("wb_unannotated");
  fs::remove(sidecarPathFor(paths[1].toStdString()));
  TrunkWorkbench wb;
  QSignalSpy scored(wb.scorer(), &DatasetScorer::scored);
  openFrame(wb, paths[1]);
  wb.setFrames(paths);
  ASSERT_TRUE(QTest::qWaitFor([&] { return wb.scorer()->lastScore().has_value(); }, 60000));
  const DatasetScore& s = *wb.scorer()->lastScore();
  EXPECT_EQ(s.annotatedFrames, 1);
  ASSERT_EQ(s.perFrame.size(), 2u);
  EXPECT_TRUE(s.perFrame[0].has_value());
  EXPECT_FALSE(s.perFrame[1].has_value());
  EXPECT_NE(wb.metricsPanel()->summaryText(Section::Dataset).indexOf("1 of 2"), -1)
      << wb.metricsPanel()->summaryText(Section::Dataset).toStdString();
#ifdef ORCHARD_CLI
  // The CLI's eval of the same files says the same, band by band: one
  // scoring path for the window, the command line and the reports.
  const std::string metrics = (fs::path(::testing::TempDir()) / "wb_unannotated_eval.json").string();
  const auto run = orchard::testing::runCli(
      ORCHARD_CLI, "eval " + paths[0].toStdString() + " " + paths[1].toStdString() + " --metrics " + metrics);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("1 of 2"), std::string::npos) << run.output;
  nlohmann::json cliTotal = nlohmann::json::parse(std::ifstream(metrics))["total"];
  nlohmann::json guiTotal =
      nlohmann::json::parse(evaluationJson(std::any_cast<const TrunkEvaluation&>(*s.total)));
  ASSERT_TRUE(cliTotal.contains("bands")) << cliTotal.dump();
  EXPECT_EQ(guiTotal["bands"], cliTotal["bands"]);
  EXPECT_EQ(guiTotal["frames"], cliTotal["frames"]);
#endif

  const int before = scored.count();
  ASSERT_TRUE(wb.annotations()->addTrunk(3.0, 0.5, 0.2));
  ASSERT_TRUE(QTest::qWaitFor([&] { return scored.count() > before; }, 60000));
  EXPECT_EQ(wb.scorer()->lastScore()->annotatedFrames, 2);
}

// Ctrl+S says where it saved (the status bar shows the workbench's notice).
TEST(TrunkWorkbenchMetrics, SavingAnnotationsSaysWhere) {
  ensureApp();
  const QStringList paths = writeDataset("wb_save_notice");
  TrunkWorkbench wb;
  openFrame(wb, paths[0]);
  QMenu menu;
  wb.populateAnnotateMenu(&menu);
  QAction* save = nullptr;
  for (QAction* a : menu.actions())
    if (a->shortcut() == QKeySequence(QKeySequence::Save)) save = a;
  ASSERT_NE(save, nullptr);
  QSignalSpy notice(&wb, &PipelineWorkbench::notice);
  ASSERT_TRUE(wb.annotations()->addTrunk(3.0, 0.5, 0.2));
  save->trigger();
  ASSERT_EQ(notice.count(), 1);
  const QString sidecar = QString::fromStdString(fs::path(sidecarPathFor(paths[0].toStdString())).filename().string());
  EXPECT_EQ(notice.at(0).at(0).toString(), QStringLiteral("Annotations saved to %1").arg(sidecar));
  EXPECT_FALSE(wb.annotations()->dirty());
  save->trigger();  // nothing new
  ASSERT_EQ(notice.count(), 2);
  EXPECT_TRUE(notice.at(1).at(0).toString().startsWith("Annotations already saved"));
}
