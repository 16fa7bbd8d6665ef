// Outputs never clobber: atomic replacement only for regular files, direct
// writes (checked) for FIFOs, devices and standard output, symlinks kept,
// temporaries of a killed run reused. Writing by rename over `--out
// /dev/null` once replaced the system's /dev/null (as root); these tests use
// device nodes of their own, never the system's, so a regression cannot.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "test_temp.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

fs::path tempDir() { return orchard::testing::scratchDir("orchard_outputs"); }
std::string tempPath(const std::string& name) { return (tempDir() / name).string(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool isCharDevice(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// A device node of the test's own: the null device (1, 3) or the full one
// (1, 7). Only root may create one; otherwise the test is skipped.
std::string ownDevice(const std::string& name, unsigned minorNumber) {
  const std::string path = tempPath(name);
  ::unlink(path.c_str());
  if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minorNumber)) != 0) return "";
  return path;
}

}  // namespace

TEST(SafeOutputs, RegularFileIsReplacedAtomicallyAndNoTemporaryRemains) {
  const std::string path = tempPath("result.json");
  writeFileAtomically(path, "first\n");
  writeFileAtomically(path, "second\n");
  EXPECT_EQ(slurp(path), "second\n");
  for (const auto& e : fs::directory_iterator(tempDir()))
    EXPECT_EQ(e.path().string().find("result.json."), std::string::npos) << e.path();
}

// kill -9 during a write leaves "<path>.orchardlab-tmp"; the next write of
// the same path takes it over, so it does not pile up.
TEST(SafeOutputs, TemporaryLeftByAKilledRunIsReusedByTheNextWrite) {
  const std::string path = tempPath("killed.xyz"), orphan = path + ".orchardlab-tmp";
  std::ofstream(orphan) << "half-written garbage that is longer than the real contents\n";
  writeFileAtomically(path, "1 2 3\n");
  EXPECT_EQ(slurp(path), "1 2 3\n");
  EXPECT_FALSE(fs::exists(orphan));
}

TEST(SafeOutputs, WriteIntoAMissingFolderOrOverAFolderFailsNamingIt) {
  const std::string dir = tempPath("gone");
  const std::string m = [&] {
    try {
      writeFileAtomically(dir + "/x.json", "x");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  EXPECT_NE(m.find("gone/x.json: cannot create a temporary file"), std::string::npos) << m;
  const std::string folder = tempPath("a_folder");
  fs::create_directories(folder);
  EXPECT_THROW(writeFileAtomically(folder, "x"), IoError);
  EXPECT_TRUE(fs::is_directory(folder));
}

TEST(SafeOutputs, SymlinkStaysASymlinkAndItsTargetIsReplaced) {
  const std::string target = tempPath("target.json"), link = tempPath("link.json");
  std::ofstream(target) << "old";
  fs::remove(link);
  fs::create_symlink(target, link);
  writeFileAtomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(target), "new");
  // A dangling link is written through: its target is created.
  const std::string dangling = tempPath("dangling.json"), missing = tempPath("missing_target.json");
  fs::remove(dangling), fs::remove(missing);
  fs::create_symlink(missing, dangling);
  writeFileAtomically(dangling, "made");
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_EQ(slurp(missing), "made");
}

TEST(SafeOutputs, FifoIsWrittenIntoNotReplaced) {
  const std::string fifo = tempPath("out.fifo");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  writeFileAtomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

// The same for a cloud, which PCL writes through a temporary of its own.
TEST(SafeOutputs, CloudToAFifoArrivesWholeAndLeavesNoTemporary) {
  PointCloud c;
  for (int i = 0; i < 100; ++i) c.points.emplace_back(0.1f * i, 1.0f, 2.0f);
  c.setUnorganized();
  const std::string fifo = tempPath("cloud.pcd");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  saveCloud(c, fifo);
  reader.join();
  const std::string copy = tempPath("cloud_copy.pcd");
  std::ofstream(copy, std::ios::binary) << received;
  EXPECT_EQ(loadCloud(copy).size(), 100u);
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().rfind("orchardlab-" + std::to_string(::getpid()) + "-", 0), std::string::npos)
        << e.path();
}

TEST(SafeOutputs, DeviceIsWrittenIntoNotReplaced) {
  const std::string null = ownDevice("null_device", 3);
  if (null.empty()) GTEST_SKIP() << "creating a device node needs root";
  writeFileAtomically(null, "discarded\n");
  EXPECT_TRUE(isCharDevice(null)) << "the device was replaced by a regular file";
}

// A full disk: every write checked, the error names the file, and the
// device stays a device.
TEST(SafeOutputs, FullDeviceGivesAnErrorNamingIt) {
  std::string full = ownDevice("full_device", 7);
  if (full.empty()) full = "/dev/full";  // not root: renaming over it is impossible anyway
  try {
    writeFileAtomically(full, std::string(100000, 'x'));
    ADD_FAILURE() << "no error writing to " << full;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(full + ": write failed: No space left on device"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(isCharDevice(full));
}

TEST(SafeOutputs, DashAndDevStdoutMeanStandardOutput) {
  for (const char* name : {"-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) EXPECT_TRUE(isStandardOutput(name));
  EXPECT_FALSE(isStandardOutput("stdout"));
  EXPECT_FALSE(isStandardOutput("./-x"));
  // Written to fd 1 directly: capture it through a pipe.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  ::dup2(fds[1], STDOUT_FILENO);
  ::close(fds[1]);
  writeFileAtomically("-", "to stdout\n");
  writeFileAtomically("/dev/stdout", "again\n");
  std::fflush(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  char buf[64] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof buf - 1);
  ::close(fds[0]);
  EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0), "to stdout\nagain\n");
}
