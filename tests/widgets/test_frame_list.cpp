// The frame list: one entry per file, whichever way the file is named.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <filesystem>
#include <fstream>

#include "annotation/frame_truth.h"
#include "common/frame_list.h"

namespace fs = std::filesystem;
using orchard::gui::FrameList;
using orchard::gui::testing::ensureApp;

TEST(FrameList, TheSameFileUnderAnotherNameIsNotAddedTwice) {
  ensureApp();
  const fs::path dir = fs::path(::testing::TempDir()) / "frame_list_dupes";
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  for (const char* name : {"a.pcd", "b.pcd"}) std::ofstream(dir / name) << "x";
  fs::create_symlink(dir / "a.pcd", dir / "link.pcd");
  FrameList list;
  QSignalSpy changed(&list, &FrameList::framesChanged);
  QSignalSpy notice(&list, &FrameList::notice);
  const QString a = QString::fromStdString((dir / "a.pcd").string());
  const QString b = QString::fromStdString((dir / "b.pcd").string());
  list.addPaths({a, b});
  ASSERT_EQ(list.count(), 2);
  EXPECT_EQ(changed.count(), 1);
  // The same file again: by its path, through "..", through a symbolic link.
  list.setCurrentRow(1);
  list.addPaths({QString::fromStdString((dir / "sub" / ".." / "a.pcd").string())});
  list.addPaths({a, QString::fromStdString((dir / "link.pcd").string())});
  EXPECT_EQ(list.count(), 2);
  EXPECT_EQ(changed.count(), 1) << "nothing new: the list did not change";
  ASSERT_EQ(notice.count(), 2);
  EXPECT_TRUE(notice.at(0).at(0).toString().contains("a.pcd"));
  // Opening just a file that is there goes to it.
  EXPECT_EQ(list.currentPath(), a);
  // A new file among known ones is added, once.
  std::ofstream(dir / "c.pcd") << "x";
  list.addPaths({b, QString::fromStdString((dir / "c.pcd").string()), b});
  EXPECT_EQ(list.count(), 3);
  EXPECT_EQ(changed.count(), 2);
}

// Each entry says what state its frame is in, from the files beside it and
// from the window (a failed load), and which pipeline reads it.
TEST(FrameList, EachFrameShowsItsStateAndPipeline) {
  ensureApp();
  const fs::path dir = fs::path(::testing::TempDir()) / "frame_list_states";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"annotated.pcd", "plain.pcd", "corrupt.pcd", "edited.pcd", "broken.pcd"})
    std::ofstream(dir / name) << "x";
  orchard::FrameTruth t;
  t.trunks = {{3, 0.5, 0.2, true}};
  orchard::saveFrameTruth(t, orchard::sidecarPathFor((dir / "annotated.pcd").string()));
  std::ofstream(orchard::sidecarPathFor((dir / "corrupt.pcd").string())) << "{\"trunks\": [";
  orchard::saveFrameTruth(t, orchard::sidecarPathFor((dir / "edited.pcd").string()) + ".autosave");
  FrameList list;
  QStringList paths;
  for (const char* name : {"annotated.pcd", "plain.pcd", "corrupt.pcd", "edited.pcd", "broken.pcd"})
    paths << QString::fromStdString((dir / name).string());
  list.addPaths(paths);
  ASSERT_EQ(list.count(), 5);
  EXPECT_EQ(list.stateAt(0), FrameList::State::Annotated);
  EXPECT_EQ(list.stateAt(1), FrameList::State::NoTruth);
  EXPECT_EQ(list.stateAt(2), FrameList::State::ReadOnly);
  EXPECT_EQ(list.stateAt(3), FrameList::State::Autosaved);
  for (int r = 0; r < 5; ++r) EXPECT_EQ(list.pipelineAt(r), "trunks") << r;
  EXPECT_TRUE(list.item(0)->text().contains("annotated"));
  EXPECT_TRUE(list.item(2)->toolTip().contains("corrupt.truth.json")) << list.item(2)->toolTip().toStdString();
  EXPECT_TRUE(list.item(3)->text().contains("autosave"));
  list.markFailed(paths[4], "broken.pcd: not a PCD file");
  EXPECT_EQ(list.stateAt(4), FrameList::State::Failed);
  EXPECT_TRUE(list.item(4)->toolTip().contains("not a PCD file"));
  // Saved since: the plain frame is annotated once refreshed.
  orchard::saveFrameTruth(t, orchard::sidecarPathFor(paths[1].toStdString()));
  list.refresh(1);
  EXPECT_EQ(list.stateAt(1), FrameList::State::Annotated);
}
