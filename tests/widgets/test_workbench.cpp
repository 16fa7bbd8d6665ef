// A pipeline plugs into the window through its workbench: the registry offers
// it, its parameter change re-runs it, and each run reports a status line.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>

#include "common/cloud_view.h"
#include "trunks/detection_table.h"
#include "trunks/top_down_view.h"
#include "common/param_model.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_workbench.h"
#include "common/workbench.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;

namespace {

// A 320x180 synthetic orchard frame with its truth: quick to run.
LoadedFrame smallOrchard() {
  OrchardSceneOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  SyntheticFrame f = renderOrchard(o);
  LoadedFrame frame;
  frame.path = "synthetic";
  frame.truth = f.truth;
  frame.cloud = std::make_shared<const PointCloud>(std::move(f.cloud));
  return frame;
}

}  // namespace

TEST(Workbench, RegistryOffersTheTrunkPipelineWithViewsAndParameters) {
  ensureApp();
  const auto all = makeWorkbenches();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front()->name(), "trunks");
  EXPECT_NE(all.front()->mainView(), nullptr);
  EXPECT_NE(all.front()->detailView(), nullptr);
  std::size_t specs = 0;
  for (const auto& g : all.front()->paramGroups()) specs += g.specs.size();
  EXPECT_EQ(specs, all.front()->model()->params().specs().size());
}

TEST(Workbench, FrameAndParameterChangesRunThePipelineAndReportStatus) {
  // Also: the 3D cloud and the top-down point image depend on the frame, the
  // plane and XYZ_P only, so a T_O change (stage 6) must not transform, bin
  // and upload every point again, and a T_P change (stage 3) must upload it.
  ensureApp();
  TrunkWorkbench wb;
  wb.runner().setDebounceMs(10);
  QSignalSpy finished(&wb, &PipelineWorkbench::runFinished);
  wb.setFrame(smallOrchard());
  ASSERT_TRUE(finished.wait(20000));
  EXPECT_TRUE(finished.at(0).at(0).toString().contains("trees"));
  EXPECT_GT(wb.table()->rowCount(), 0);
  EXPECT_EQ(wb.cloudView()->cloudsSet(), 1);
  EXPECT_EQ(wb.topDownView()->pointImagesMade(), 1);
  const auto accepted = [&] {
    int n = 0;
    for (const auto& d : wb.cloudView()->detections()) n += d.accepted;
    return n;
  };
  ASSERT_GT(accepted(), 0);
  wb.model()->set("t_o", 1e5);  // nothing passes: the table shows no accepted rows
  ASSERT_TRUE(finished.wait(20000));
  EXPECT_TRUE(finished.last().at(0).toString().contains("trees 0"));
  EXPECT_EQ(wb.runner().lastFirstRecomputed(), trunks::trunkPipeline().stageOf("t_o"));
  EXPECT_EQ(accepted(), 0);  // the 3D marks did follow
  EXPECT_EQ(wb.cloudView()->cloudsSet(), 1);
  EXPECT_EQ(wb.topDownView()->pointImagesMade(), 1);
  wb.model()->set("t_p", 0.3);
  ASSERT_TRUE(finished.wait(20000));
  EXPECT_EQ(wb.cloudView()->cloudsSet(), 2);          // XYZ_P changed, and the ground colouring with it
  EXPECT_EQ(wb.topDownView()->pointImagesMade(), 1);  // the plane did not
}
