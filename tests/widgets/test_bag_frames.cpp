// A robot recording in the GUI: opening a bag asks which topic holds the
// frames (the dialog lists its topics), the chosen messages become frames
// named by bag, topic and stamp, a time slider walks them, and the window
// runs the pipeline on them as on files.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QComboBox>
#include <QLabel>
#include <QSignalSpy>
#include <QSlider>
#include <QTableWidget>
#include <QTest>
#include <filesystem>

#include "common/bag_dialog.h"
#include "common/bag_time_slider.h"
#include "common/frame_list.h"
#include "common/workbench.h"
#include "io/bag/bag_writer.h"
#include "io/cloud_io.h"
#include "registry/pipelines.h"
#include "synth/orchard_scene.h"
#include "test_temp.h"
#include "window/main_window.h"

using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kStart = 1690000000LL * 1000000000LL;

// Five small orchard clouds at 10 Hz and a camera_info topic, as ROS 2 bag.
QString writeCloudBag(const std::string& suite) {
  const fs::path dir = orchard::testing::scratchDir(suite);
  std::vector<orchard::bag::OutMessage> m;
  for (int i = 0; i < 5; ++i) {
    orchard::OrchardSceneOptions o;
    o.seed = 10 + i;
    o.camera.width = 320;
    o.camera.height = 180;
    const std::int64_t t = kStart + i * 100000000LL;
    m.push_back({"/zed/points", t, orchard::bag::cloudMessage(orchard::renderOrchard(o).cloud, t, "zed")});
    m.push_back({"/zed/left/camera_info", t, orchard::bag::cameraInfoMessage({350, 350, 160, 90, 320, 180, 0.001}, t, "zed")});
  }
  const std::string bag = (dir / "orchard_ros2").string();
  orchard::bag::writeRos2Bag(bag, m);
  return QString::fromStdString(bag);
}

}  // namespace

TEST(BagFrames, TheDialogListsTopicsAndChoosesFramesByTopicEveryAndWindow) {
  ensureApp();
  const QString bag = writeCloudBag("BagDialog");
  FrameList list;
  QSignalSpy opened(&list, &FrameList::bagOpened);
  list.addPaths({bag});
  ASSERT_EQ(opened.count(), 1);  // a bag is not a folder of frames: the window asks
  EXPECT_EQ(list.count(), 0);

  BagDialog d(bag);
  auto* topics = d.findChild<QTableWidget*>("bagTopics");
  ASSERT_TRUE(topics);
  ASSERT_EQ(topics->rowCount(), 2);
  EXPECT_EQ(topics->item(1, 0)->text(), "/zed/points");
  EXPECT_EQ(topics->item(1, 2)->text(), "5");
  auto* topic = d.findChild<QComboBox*>("bagTopic");
  ASSERT_EQ(topic->count(), 1);  // camera_info is no frame
  EXPECT_EQ(topic->itemText(0), "/zed/points");
  EXPECT_EQ(d.frames().size(), 5);
  d.setEvery(2);
  EXPECT_EQ(d.frames().size(), 3);
  d.setWindow(0.1, 0.3);  // 0.1, 0.2, 0.3 s; every second: 0.1 and 0.3
  ASSERT_EQ(d.frames().size(), 2);
  EXPECT_EQ(d.frames()[1], bag + "#/zed/points@1690000000.300000000");
  EXPECT_TRUE(d.findChild<QLabel*>("bagResult")->text().startsWith("2 frame"));
  d.setEvery(1);
  d.setWindow(-1, -1);

  list.addPaths(d.frames());
  ASSERT_EQ(list.count(), 5);
  EXPECT_EQ(list.item(1)->text(), "orchard_ros2  /zed/points @ 1690000000.100");
  EXPECT_EQ(list.pipelineAt(1), "trunks");  // a PointCloud2 goes where a cloud goes
}

TEST(BagFrames, TheTimeSliderWalksTheFramesOfTheBag) {
  ensureApp();
  const QString bag = writeCloudBag("BagTimeSlider");
  FrameList list;
  BagTimeSlider slider(&list);
  BagDialog d(bag);
  list.addPaths(d.frames());
  list.setCurrentRow(0);
  EXPECT_FALSE(slider.isHidden());
  EXPECT_EQ(slider.slider()->maximum(), 400);  // ms from the first frame to the last
  slider.slider()->setValue(290);  // nearest: the frame at 0.3 s
  EXPECT_EQ(list.currentRow(), 3);
  EXPECT_EQ(slider.text(), "+0.300 s of 0.400 s, frame 4 of 5");
  list.setCurrentRow(1);  // and the slider follows the list
  EXPECT_EQ(slider.slider()->value(), 100);
  // A file among them: no slider.
  const fs::path file = orchard::testing::scratchDir("BagTimeSlider") / "file.pcd";
  orchard::PointCloud c;
  c.points = {{1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  c.setUnorganized();
  orchard::savePcd(c, file.string());
  list.addPaths({QString::fromStdString(file.string())});
  list.setCurrentRow(list.count() - 1);
  EXPECT_TRUE(slider.isHidden());
}

// The whole sequence a user goes through: open the bag with the window,
// choose its topic in the dialog, and the trunk pipeline runs on its frames.
TEST(BagFrames, TheWindowOpensABagRunsItsFramesAndStepsThroughThem) {
  ensureApp();
  const QString bag = writeCloudBag("BagWindow");
  MainWindow::Options o;
  o.files = {bag};
  o.restoreLayout = false;
  MainWindow w(o);
  w.resize(1400, 900);
  w.show();
  BagDialog* dialog = nullptr;
  for (int i = 0; i < 100 && !dialog; ++i) {
    QTest::qWait(20);
    dialog = w.findChild<BagDialog*>();
  }
  ASSERT_TRUE(dialog) << "opening a bag shows its topics";
  EXPECT_TRUE(dialog->isVisible());
  dialog->accept();
  QTest::qWait(50);
  ASSERT_EQ(w.frames()->count(), 5);
  EXPECT_EQ(w.frames()->currentRow(), 0);
  EXPECT_EQ(w.activeWorkbench().name(), "trunks");
  QSignalSpy finished(&w.activeWorkbench(), &PipelineWorkbench::runFinished);
  for (int row = 1; row < 3; ++row) {
    w.frames()->setCurrentRow(row);
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() >= row, 20000);
  }
  auto* error = w.findChild<QLabel*>("loadError");
  ASSERT_TRUE(error);
  EXPECT_FALSE(error->isVisible()) << error->text().toStdString();
  EXPECT_EQ(w.frames()->stateAt(2), FrameList::State::NoTruth);
}
