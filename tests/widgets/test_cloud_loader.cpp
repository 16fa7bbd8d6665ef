// Frames load off the GUI thread: the result (naming the sidecar beside the
// cloud) arrives by signal, a bad file gives a message naming it, and a
// cancelled or superseded load delivers nothing.
#include <gtest/gtest.h>

#include <QDir>

#include "widgets/test_app.h"

#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <fstream>

#include "common/cloud_loader.h"
#include "annotation/frame_truth.h"

using namespace orchard;
using orchard::gui::CloudLoader;
using orchard::gui::LoadedFrame;

namespace {

using orchard::gui::testing::ensureApp;

QString writeCloud(const std::string& name, bool withTruth) {
  const std::string path = ::testing::TempDir() + "/" + name + ".xyz";
  std::ofstream(path) << "1 0 0\n2 0 0\n3 1 0\n4 1 1\n";
  if (withTruth) {
    FrameTruth t;
    t.trunks.push_back({3.0, 1.0, 0.4, true});
    saveFrameTruth(t, ::testing::TempDir() + "/" + name + ".truth.json");
  }
  return QString::fromStdString(path);
}

}  // namespace

TEST(CloudLoader, LoadsCloudInTheBackgroundAndNamesItsSidecar) {
  ensureApp();
  CloudLoader loader;
  QSignalSpy loaded(&loader, &CloudLoader::loaded);
  loader.load(writeCloud("loader_ok", true));
  ASSERT_TRUE(loaded.wait(10000));
  const auto frame = loaded.at(0).at(0).value<LoadedFrame>();
  ASSERT_TRUE(frame.cloud);
  EXPECT_EQ(frame.cloud->size(), 4u);
  EXPECT_EQ(QDir::cleanPath(frame.truthPath),
            QDir::cleanPath(QString::fromStdString(::testing::TempDir() + "/loader_ok.truth.json")));
  EXPECT_FALSE(frame.truth.has_value());  // the annotation document reads the sidecar
  EXPECT_FALSE(loader.busy());
}

TEST(CloudLoader, CorruptSidecarDoesNotStopTheFrame) {
  ensureApp();
  CloudLoader loader;
  QSignalSpy loaded(&loader, &CloudLoader::loaded);
  const QString cloud = writeCloud("loader_corrupt_truth", false);
  std::ofstream(::testing::TempDir() + "/loader_corrupt_truth.truth.json") << "{ not json";
  loader.load(cloud);
  ASSERT_TRUE(loaded.wait(10000));
  EXPECT_EQ(loaded.at(0).at(0).value<LoadedFrame>().cloud->size(), 4u);
}

TEST(CloudLoader, BadFileFailsWithItsName) {
  ensureApp();
  CloudLoader loader;
  QSignalSpy failed(&loader, &CloudLoader::failed);
  const std::string path = ::testing::TempDir() + "/loader_bad.pcd";
  std::ofstream(path) << "not a pcd";
  loader.load(QString::fromStdString(path));
  ASSERT_TRUE(failed.wait(10000));
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("loader_bad.pcd"));
}

TEST(CloudLoader, CancelledOrSupersededLoadDeliversNothing) {
  ensureApp();
  CloudLoader loader;
  QSignalSpy loaded(&loader, &CloudLoader::loaded);
  loader.load(writeCloud("loader_first", false));
  loader.load(writeCloud("loader_second", false));  // supersedes the first
  ASSERT_TRUE(loaded.wait(10000));
  QTest::qWait(200);
  ASSERT_EQ(loaded.count(), 1);
  EXPECT_TRUE(loaded.at(0).at(0).value<LoadedFrame>().path.contains("loader_second"));
  loader.load(writeCloud("loader_third", false));
  loader.cancel();
  QTest::qWait(500);
  EXPECT_EQ(loaded.count(), 1);
}
