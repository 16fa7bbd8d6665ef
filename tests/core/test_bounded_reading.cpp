// Readers that check before they trust: what a header declares must fit the
// file's bytes and the memory budget, the file must be a regular file, and a
// header that disagrees with its data is refused instead of half-read. Each
// test is one of the defects a hostile-input review found (issue "Hardening").
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/image_file.h"
#include "framework/input_limits.h"
#include "io/cloud_io.h"
#include "test_temp.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) { return orchard::testing::scratchPath("orchard_bounded", name); }

void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void put(std::string& s, std::size_t at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

// A LAS 1.2 header for `count` points of `recordLength` bytes, point format
// byte `format`, followed by `count` zero records.
std::string lasFile(int format, int recordLength, std::uint32_t count) {
  std::string s(227 + static_cast<std::size_t>(count) * recordLength, '\0');
  std::memcpy(&s[0], "LASF", 4);
  s[24] = 1, s[25] = 2;
  put(s, 94, 227, 2);
  put(s, 96, 227, 4);
  s[104] = static_cast<char>(format);
  put(s, 105, recordLength, 2);
  put(s, 107, count, 4);
  const double scale = 0.01;
  std::uint64_t bits;
  std::memcpy(&bits, &scale, 8);
  for (int a = 0; a < 3; ++a) put(s, 131 + 8 * a, bits, 8);
  return s;
}

std::string pcdHeader(const std::string& encoding, std::uint64_t points) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nPOINTS " + std::to_string(points) + "\nDATA " + encoding + "\n";
}

std::string floats(int n, bool bigEndian) {
  std::string s;
  for (int i = 0; i < n; ++i)
    for (float v : {0.1f * i, 1.0f, 0.5f + 0.01f * i}) {
      char b[4];
      std::memcpy(b, &v, 4);
      if (bigEndian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      s.append(b, 4);
    }
  return s;
}

// Sets an environment variable for one test.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& v) : name(n) { ::setenv(n.c_str(), v.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

}  // namespace

// A 64 KB LAS with one point of record length 65,535 made the reader
// allocate 65,536 records (4.3 GB) up front. Its buffer is now sized by the
// file's points, so it loads its one point within a small budget.
TEST(BoundedReading, LasWithHugeRecordLengthLoadsItsOnePointInLittleMemory) {
  const std::string path = tempPath("one_point.las");
  writeBytes(path, lasFile(0, 65535, 1));
  ScopedEnv budget("ORCHARDLAB_MEMORY_BUDGET", "16M");
  const PointCloud c = loadCloud(path);
  EXPECT_EQ(c.size(), 1u);
}

// A declared point count the memory budget cannot hold is refused before
// any allocation, naming the file, the count and both sizes.
TEST(BoundedReading, CountsBeyondTheMemoryBudgetAreRefusedNamingTheNumbers) {
  const std::string las = tempPath("budget.las");
  writeBytes(las, lasFile(0, 20, 200000));
  ScopedEnv budget("ORCHARDLAB_MEMORY_BUDGET", "1M");
  const std::string m = errorOf([&] { loadCloud(las); });
  EXPECT_NE(m.find("budget.las: refused: 200000 points would need"), std::string::npos) << m;
  EXPECT_NE(m.find("ORCHARDLAB_MEMORY_BUDGET"), std::string::npos) << m;

  const std::string pcd = tempPath("budget.pcd");
  writeBytes(pcd, pcdHeader("binary", 200000) + floats(200000, false));
  const std::string p = errorOf([&] { loadCloud(pcd); });
  EXPECT_NE(p.find("budget.pcd: refused: 200000 points would need"), std::string::npos) << p;
}

TEST(BoundedReading, MemoryBudgetSettingIsParsedWithUnits) {
  {
    ScopedEnv b("ORCHARDLAB_MEMORY_BUDGET", "3G");
    EXPECT_EQ(readerMemoryBudget(), 3ull << 30);
  }
  {
    ScopedEnv b("ORCHARDLAB_MEMORY_BUDGET", "512K");
    EXPECT_EQ(readerMemoryBudget(), 512ull << 10);
  }
  // Unreadable settings fall back to the machine's (a positive figure).
  for (const char* bad : {"-5", "lots", "5GB", ""}) {
    ScopedEnv b("ORCHARDLAB_MEMORY_BUDGET", bad);
    EXPECT_GT(readerMemoryBudget(), 1ull << 20) << bad;
  }
}

// A 3 KB binary_compressed PCD claiming 200 M points took 6.35 GB before it
// was refused: LZF cannot expand 3000 bytes to 2.4 GB, so it is refused at once.
TEST(BoundedReading, CompressedPcdClaimingMorePointsThanItsBytesCanHoldIsRefused) {
  std::string body(8 + 3000, '\0');
  put(body, 0, 3000, 4);
  put(body, 4, 200000000ull * 12, 4);
  const std::string path = tempPath("bomb.pcd");
  writeBytes(path, pcdHeader("binary_compressed", 200000000) + body);
  const std::string m = errorOf([&] { loadCloud(path); });
  EXPECT_NE(m.find("bomb.pcd: corrupt: 3000 compressed bytes cannot expand to the 2400000000 bytes"), std::string::npos)
      << m;
}

// WIDTH/POINTS half the real count loaded half the points without a word.
TEST(BoundedReading, PcdWhoseHeaderDeclaresFewerPointsThanItsDataIsRefused) {
  const std::string bin = tempPath("half.pcd"), ascii = tempPath("half_ascii.pcd");
  writeBytes(bin, pcdHeader("binary", 50) + floats(100, false));
  std::string lines;
  for (int i = 0; i < 100; ++i) lines += std::to_string(0.1 * i) + " 1 0.5\n";
  writeBytes(ascii, pcdHeader("ascii", 50) + lines);
  for (const auto& path : {bin, ascii}) {
    const std::string m = errorOf([&] { loadCloud(path); });
    EXPECT_NE(m.find(fs::path(path).filename().string() + ": the data holds more than the 50 points"), std::string::npos)
        << m;
  }
  // PCL pads binary files with zeros up to a page: still read.
  const std::string padded = tempPath("padded.pcd");
  writeBytes(padded, pcdHeader("binary", 100) + floats(100, false) + std::string(3000, '\0'));
  EXPECT_EQ(loadCloud(padded).size(), 100u);
  // A newline after the last ASCII line is no extra point either.
  const std::string tidy = tempPath("tidy.pcd");
  writeBytes(tidy, pcdHeader("ascii", 100) + lines + "\n\n");
  EXPECT_EQ(loadCloud(tidy).size(), 100u);
}

TEST(BoundedReading, PlyWithMoreVerticesThanDeclaredIsRefused) {
  const std::string path = tempPath("half.ply");
  writeBytes(path, "ply\nformat binary_little_endian 1.0\nelement vertex 50\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n" + floats(100, false));
  const std::string m = errorOf([&] { loadCloud(path); });
  EXPECT_NE(m.find("half.ply: the data holds more than the 50 vertices"), std::string::npos) << m;
}

// A little-endian body under a binary_big_endian header loaded garbage.
TEST(BoundedReading, PlyByteOrderMislabelIsDetectedAndTheTrueOrderStillLoads) {
  const std::string header = "element vertex 100\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::string wrong = tempPath("wrong_order.ply"), right = tempPath("big_endian.ply");
  writeBytes(wrong, "ply\nformat binary_big_endian 1.0\n" + header + floats(100, false));
  writeBytes(right, "ply\nformat binary_big_endian 1.0\n" + header + floats(100, true));
  const std::string m = errorOf([&] { loadCloud(wrong); });
  EXPECT_NE(m.find("wrong_order.ply: the vertex coordinates read as little-endian numbers, but the header says "
                   "binary_big_endian"),
            std::string::npos)
      << m;
  const PointCloud c = loadCloud(right);
  ASSERT_EQ(c.size(), 100u);
  EXPECT_FLOAT_EQ(c.points[10].x(), 1.0f);
  EXPECT_FLOAT_EQ(c.points[10].z(), 0.6f);
}

// Format 99 has bit 6 set, and got the "it is LAZ, convert it" advice.
TEST(BoundedReading, LasFormatOutsideZeroToTenIsInvalidNotLaz) {
  const std::string bad = tempPath("format99.las"), laz = tempPath("really.las");
  writeBytes(bad, lasFile(99, 20, 1));
  writeBytes(laz, lasFile(0x80 | 3, 34, 1));
  const std::string m = errorOf([&] { loadCloud(bad); });
  EXPECT_NE(m.find("format99.las: invalid point data format 99 (LAS defines formats 0 to 10)"), std::string::npos) << m;
  EXPECT_EQ(m.find("LAZ"), std::string::npos) << m;
  EXPECT_NE(errorOf([&] { loadCloud(laz); }).find("LAZ-compressed"), std::string::npos);
}

// A FIFO as input blocked forever; devices and directories gave parse errors.
TEST(BoundedReading, FifoDeviceAndDirectoryInputsAreRefusedByFileType) {
  const std::string fifo = tempPath("pipe.pcd");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(errorOf([&] { loadCloud(fifo); }).find("pipe.pcd: cannot open file: it is a FIFO (named pipe), not a file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readFile(fifo); }).find("it is a FIFO"), std::string::npos);
  const std::string fifoImage = tempPath("pipe.png");
  ::unlink(fifoImage.c_str());
  ASSERT_EQ(::mkfifo(fifoImage.c_str(), 0644), 0);
  EXPECT_NE(errorOf([&] { readImageFile(fifoImage, 0); }).find("pipe.png: cannot open file: it is a FIFO"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readFile("/dev/zero"); }).find("/dev/zero: cannot open file: it is a character device"),
            std::string::npos);
  const std::string dir = tempPath("folder.pcd");
  fs::create_directories(dir);
  EXPECT_NE(errorOf([&] { loadCloud(dir); }).find("folder.pcd: cannot open file: it is a directory"),
            std::string::npos);
}

// Found by fuzzing: PCL's header loop reads on past DATA while lines start
// with a keyword, so binary data beginning "COLUMNS" redefined the fields
// after our size checks and PCL read out of bounds (SIGSEGV).
TEST(BoundedReading, BinaryDataThatPclWouldReadAsAHeaderLineIsRefused) {
  for (const std::string& start : {std::string("COLUMNS a b\n"), std::string("\n# x\nWIDTH 9\n")}) {
    std::string body = start;
    body.resize(12 * 100, '\x01');
    const std::string path = tempPath("header_in_data.pcd");
    writeBytes(path, pcdHeader("binary", 100) + body);
    const std::string m = errorOf([&] { loadCloud(path); });
    EXPECT_NE(m.find("header_in_data.pcd: corrupt: the binary point data begins with"), std::string::npos) << m;
  }
  // Data that merely starts with '#' or a newline is fine.
  std::string ok = "#" + floats(100, false).substr(1);
  writeBytes(tempPath("hash.pcd"), pcdHeader("binary", 100) + ok);
  EXPECT_EQ(loadCloud(tempPath("hash.pcd")).size(), 100u);
}
