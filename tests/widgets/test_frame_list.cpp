// The frame list: one entry per file, whichever way the file is named.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <filesystem>
#include <fstream>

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
