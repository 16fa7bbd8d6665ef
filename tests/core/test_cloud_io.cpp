// Point-cloud I/O: round trips through every writer, hand-built files for the
// variants the writers never produce (LAS 1.4, extra bytes, VLRs, PLY
// layouts), and corrupt inputs, each of which must give an IoError naming the
// file and the problem.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "framework/errors.h"
#include "framework/rng.h"
#include "io/cloud_io.h"
#include "test_temp.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) { return orchard::testing::scratchPath("orchard_io", name); }

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}
std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

PointCloud makeCloud(std::size_t n, bool colour, bool intensity, std::uint64_t seed = 7) {
  Rng rng(seed);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(0, 30));
    if (colour) c.rgb.push_back(static_cast<std::uint32_t>(rng.next() & 0xFFFFFF));
    if (intensity) c.intensity.push_back(static_cast<float>(rng.below(4000)));
  }
  c.setUnorganized();
  return c;
}

void expectSame(const PointCloud& a, const PointCloud& b, float tol) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.hasColor(), b.hasColor());
  ASSERT_EQ(a.hasIntensity(), b.hasIntensity());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float u = a.points[i][k], v = b.points[i][k];
      ASSERT_TRUE(std::isnan(u) ? std::isnan(v) : std::abs(u - v) <= tol) << i << "/" << k << ": " << u << " vs " << v;
    }
    if (a.hasColor()) {
      ASSERT_EQ(a.rgb[i], b.rgb[i]) << "point " << i;
    }
    if (a.hasIntensity()) {
      ASSERT_FLOAT_EQ(a.intensity[i], b.intensity[i]) << "point " << i;
    }
  }
}

// Runs fn, which must throw IoError whose message names the file and contains `part`.
template <typename Fn>
void expectIoError(Fn fn, const std::string& path, const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "no IoError for " << path;
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(fs::path(path).filename().string()), std::string::npos) << m;
    EXPECT_NE(m.find(part), std::string::npos) << "expected '" << part << "' in: " << m;
  }
}

// Writes `bytes` to `name`; loading it must fail with a message containing `part`.
void expectRejected(const std::string& name, const std::string& bytes, const std::string& part) {
  const std::string path = tempPath(name);
  writeBytes(path, bytes);
  expectIoError([&] { loadCloud(path); }, path, part);
}

// LAS files built byte by byte, for the layouts writeLas never produces.
struct LasPoint {
  std::int32_t x, y, z;
  std::uint16_t intensity, r, g, b;
};
std::string buildLas(int minor, int format, int recordLength, const std::vector<LasPoint>& pts,
                     const double scale[3], const double offset[3], int vlrBytes = 0) {
  const int headerSize = minor >= 4 ? 375 : 227;
  std::string s(headerSize + vlrBytes + pts.size() * recordLength, '\0');
  auto put = [&](std::size_t at, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  };
  auto putD = [&](std::size_t at, double d) { std::uint64_t bits; std::memcpy(&bits, &d, 8); put(at, bits, 8); };
  std::memcpy(&s[0], "LASF", 4);
  s[24] = 1;
  s[25] = static_cast<char>(minor);
  put(94, headerSize, 2);
  put(96, headerSize + vlrBytes, 4);
  put(100, vlrBytes ? 1 : 0, 4);
  s[104] = static_cast<char>(format);
  put(105, recordLength, 2);
  put(107, format >= 6 ? 0 : pts.size(), 4);  // LAS 1.4: legacy count 0 for formats 6+
  for (int a = 0; a < 3; ++a) putD(131 + 8 * a, scale[a]), putD(155 + 8 * a, offset[a]);
  if (minor >= 4) put(247, pts.size(), 8);
  const int rgbAt = format == 2 ? 20 : format == 3 ? 28 : format >= 7 ? 30 : -1;
  std::size_t at = headerSize + vlrBytes;
  for (const auto& p : pts) {
    put(at, static_cast<std::uint32_t>(p.x), 4), put(at + 4, static_cast<std::uint32_t>(p.y), 4);
    put(at + 8, static_cast<std::uint32_t>(p.z), 4), put(at + 12, p.intensity, 2);
    if (rgbAt >= 0) put(at + rgbAt, p.r, 2), put(at + rgbAt + 2, p.g, 2), put(at + rgbAt + 4, p.b, 2);
    static const int kMinLength[] = {20, 28, 26, 34, 57, 63, 30, 36, 38};
    for (int k = kMinLength[format]; k < recordLength; ++k) s[at + k] = '\x5A';  // extra bytes
    at += recordLength;
  }
  return s;
}
const double kScale[3] = {0.001, 0.001, 0.01};
const double kOffset[3] = {1000.0, -2000.0, 50.0};

}  // namespace

// ---------------------------------------------------------------- PCD

void pcdRoundTrip(const std::string& encoding) {
  const PointCloud c = makeCloud(500, true, true);
  const std::string path = tempPath("rt_" + encoding + ".pcd");
  savePcd(c, path, encoding);
  EXPECT_NE(readBytes(path).find("DATA " + encoding + "\n"), std::string::npos);
  const PointCloud back = loadCloud(path);
  expectSame(c, back, 0.0f);
  EXPECT_TRUE(back.source == path && !back.isOrganized());
}
TEST(PcdIo, RoundTripAscii) { pcdRoundTrip("ascii"); }
TEST(PcdIo, RoundTripBinary) { pcdRoundTrip("binary"); }
TEST(PcdIo, RoundTripBinaryCompressed) { pcdRoundTrip("binary_compressed"); }

TEST(PcdIo, OrganizedCloudKeepsWidthHeightAndMissingPoints) {
  PointCloud c = makeCloud(12, true, false);
  c.width = 4, c.height = 3;
  c.points[5].setConstant(std::numeric_limits<float>::quiet_NaN());
  for (const char* enc : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = tempPath(std::string("organized_") + enc + ".pcd");
    savePcd(c, path, enc);
    const PointCloud back = readPcd(path);
    EXPECT_EQ(back.width, 4u) << enc;
    EXPECT_EQ(back.height, 3u) << enc;
    EXPECT_EQ(back.countFinite(), 11u) << enc;
    expectSame(c, back, 0.0f);
  }
}

TEST(PcdIo, ReadsPclStyleFloatRgbAndSkipsOtherFields) {
  const std::string path = tempPath("float_rgb.pcd");
  float packed;
  const std::uint32_t bits = 0x00FF8040u;
  std::memcpy(&packed, &bits, 4);
  std::string head = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x rgb\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
                     "COUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  const float rec[10] = {1, 2, 3, 9, packed, 4, 5, 6, 9, packed};
  writeBytes(path, head + std::string(reinterpret_cast<const char*>(rec), sizeof rec));
  const PointCloud c = readPcd(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  ASSERT_TRUE(c.hasColor());
  EXPECT_EQ(c.rgb[0], 0xFF8040u);
  EXPECT_FALSE(c.hasIntensity());
}

TEST(PcdIo, TruncatedFilesReportExpectedAndFoundSizes) {
  const std::string bin = tempPath("trunc_bin.pcd"), comp = tempPath("trunc_comp.pcd"),
                    ascii = tempPath("trunc_ascii.pcd");
  savePcd(makeCloud(100, false, false), bin, "binary");
  std::string bytes = readBytes(bin);
  const std::size_t body = bytes.find("DATA binary\n") + 12;
  ASSERT_EQ(bytes.size(), body + 1200);  // PCL's page padding is trimmed
  writeBytes(bin, bytes.substr(0, body + 700));
  expectIoError([&] { loadCloud(bin); }, bin, "truncated: expected 1200 bytes of point data, found 700");
  savePcd(makeCloud(300, true, false), comp, "binary_compressed");
  bytes = readBytes(comp);
  writeBytes(comp, bytes.substr(0, bytes.size() - 100));
  expectIoError([&] { loadCloud(comp); }, comp, "truncated: expected");
  savePcd(makeCloud(10, false, false), ascii, "ascii");
  bytes = readBytes(ascii);
  writeBytes(ascii, bytes.substr(0, bytes.rfind('\n', bytes.size() - 2) + 1));
  expectIoError([&] { loadCloud(ascii); }, ascii, "truncated: expected 10 lines of point data, found 9");
}

TEST(PcdIo, CorruptHeadersAndBodiesAreRejected) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n",
       "no 'z' field (fields: x y)"},
      {head + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA binary\n", "contains no points"},
      {head + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n", "POINTS 3 differs"},
      {head + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n", "line 11: expected 3 numbers, found 2"},
      {head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 x3\n", "line 10: 'x3' is not a number"},
      {head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA lzma\n", "unknown PCD DATA encoding"},
      {head + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "no HEIGHT line"},
      {"FIELDS x y z\nTYPE F F F\nSIZE 4 4 4\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "out of order"},
      {"FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "unsupported type"},
      {"", "empty file"},
      {std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "not a PCD file"}};
  for (std::size_t i = 0; i < cases.size(); ++i)
    expectRejected("corrupt_" + std::to_string(i) + ".pcd", cases[i].first, cases[i].second);
  const std::string path = tempPath("bad_comp_size.pcd");
  savePcd(makeCloud(50, false, false), path, "binary_compressed");
  std::string bytes = readBytes(path);
  const std::size_t body = bytes.find("DATA binary_compressed\n") + 23;
  bytes[body + 4] = static_cast<char>(bytes[body + 4] + 1);  // uncompressed size off by one
  writeBytes(path, bytes);
  expectIoError([&] { loadCloud(path); }, path, "corrupt: the compressed block expands to 601 bytes");
}

// ---------------------------------------------------------------- PLY

TEST(PlyIo, RoundTripBinaryAndAscii) {
  const PointCloud c = makeCloud(300, true, true);
  for (bool binary : {true, false}) {
    const std::string path = tempPath(binary ? "rt_bin.ply" : "rt_ascii.ply");
    savePly(c, path, binary);
    expectSame(c, loadCloud(path), 0.0f);
  }
  const PointCloud plain = makeCloud(20, false, false);
  saveCloud(plain, tempPath("plain.ply"));
  expectSame(plain, loadCloud(tempPath("plain.ply")), 0.0f);
}

TEST(PlyIo, ReadsDoubleCoordinatesColourAndIgnoresFaces) {
  const std::string path = tempPath("mesh.ply");
  writeBytes(path, "ply\nformat ascii 1.0\ncomment hand made\nelement vertex 3\nproperty double x\n"
                   "property double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
                   "property uchar blue\nproperty float intensity\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n"
                   "0.5 1.5 2.5 255 0 16 7\n1 2 3 1 2 3 8\n4 5 6 0 0 0 9\n3 0 1 2\n");
  const PointCloud c = loadCloud(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.5f, 1.5f, 2.5f));
  ASSERT_TRUE(c.hasColor());
  EXPECT_EQ(c.rgb[0], 0xFF0010u);
  EXPECT_EQ(c.rgb[1], 0x010203u);
  ASSERT_TRUE(c.hasIntensity());
  EXPECT_FLOAT_EQ(c.intensity[2], 9.0f);
}

TEST(PlyIo, TruncatedAndUnsafeLayoutsAreRejected) {
  const std::string trunc = tempPath("trunc.ply");
  savePly(makeCloud(100, false, false), trunc, true);
  const std::string bytes = readBytes(trunc);
  writeBytes(trunc, bytes.substr(0, bytes.size() - 60));
  expectIoError([&] { loadCloud(trunc); }, trunc, "truncated: expected 1200 bytes of vertex data, found 1140");
  // Layouts PCL's reader would assert (abort) on, or misread, must be refused first.
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"element vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "no 'z' vertex property"},
      {"element vertex 1\n" + xyz + "property uchar green\nproperty uchar blue\nend_header\n1 2 3 4 5\n",
       "red, green, blue"},
      {"element vertex 1\n" + xyz + "property uchar blue\nproperty uchar green\nproperty uchar red\n"
       "end_header\n1 2 3 4 5 6\n", "red, green, blue"},
      {"element vertex 1\n" + xyz + "property list uchar float n\nend_header\n1 2 3 1 5\n", "list properties"},
      {"obj_info num_cols 2\nobj_info num_rows 2\nelement vertex 1\n" + xyz + "end_header\n1 2 3\n",
       "num_cols x num_rows does not match"},
      {"element vertex 1\n" + xyz + "element range_grid 1\nproperty list uchar int vertex_indices\n"
       "end_header\n1 2 3\n1 -5\n", "range_grid"},
      {"element vertex 2\n" + xyz + "end_header\n1 2 3\n", "truncated: expected 2 vertex lines, found 1"},
      {"element vertex 0\n" + xyz + "end_header\n", "contains no points"},
      {"elemnet vertex 1\n" + xyz + "end_header\n1 2 3\n", "invalid PLY header line"}};
  for (std::size_t i = 0; i < cases.size(); ++i)
    expectRejected("unsafe_" + std::to_string(i) + ".ply", "ply\nformat ascii 1.0\n" + cases[i].first,
                   cases[i].second);
  expectRejected("junk.ply", "hello world\n", "not a PLY file");
}

// ---------------------------------------------------------------- text

TEST(TextIo, DetectsEachDelimiterWithoutHeader) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"comma.csv", "1.5,2,3\n4,5,6e1\n"}, {"semi.txt", "1.5;2;3\n4;5;6e1\n"},
      {"tab.xyz", "1.5\t2\t3\n4\t5\t6e1\n"}, {"space.xyz", "  1.5  2 3\n4 5   6e1  \n"}};
  for (const auto& [name, text] : cases) {
    writeBytes(tempPath(name), text);
    const PointCloud c = loadCloud(tempPath(name));
    ASSERT_EQ(c.size(), 2u) << name;
    EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, 2, 3)) << name;
    EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 60)) << name;
    EXPECT_FALSE(c.hasColor() || c.hasIntensity()) << name;
  }
}

TEST(TextIo, ColumnCountSelectsLayoutWithoutHeader) {
  writeBytes(tempPath("four.txt"), "# comment\n\n// another\n1 2 3 40\r\n");
  writeBytes(tempPath("six.txt"), "1,2,3,255,128,0\n");
  writeBytes(tempPath("seven.txt"), "1;2;3;10;20;30;0.25\n");
  const PointCloud c4 = loadCloud(tempPath("four.txt")), c6 = loadCloud(tempPath("six.txt")),
                   c7 = loadCloud(tempPath("seven.txt"));
  EXPECT_TRUE(c4.hasIntensity() && !c4.hasColor());
  EXPECT_FLOAT_EQ(c4.intensity[0], 40.0f);
  ASSERT_TRUE(c6.hasColor() && !c6.hasIntensity());
  EXPECT_EQ(c6.rgb[0], 0xFF8000u);
  ASSERT_TRUE(c7.hasColor() && c7.hasIntensity());
  EXPECT_EQ(c7.rgb[0], 0x0A141Eu);
  EXPECT_FLOAT_EQ(c7.intensity[0], 0.25f);
}

TEST(TextIo, HeaderNamesColumnsInAnyOrderAndCase) {
  const std::string path = tempPath("header.csv");
  writeBytes(path, "label,\"Z\",Intensity,X,Red,Green,Blue,Y\ntree,3,7,1,1.0,0.5,0\nrow,6,8,4,0,0,1,5\n");
  // second line is short: error with its line number
  expectIoError([&] { loadCloud(path); }, path, "line 2: expected 8 numbers, found 7");
  writeBytes(path, "label,\"Z\",Intensity,X,Red,Green,Blue,Y\ntree,3,7,1,1.0,0.5,0,2\nrow,6,8,4,0,0,1,5\n");
  const PointCloud c = loadCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_FLOAT_EQ(c.intensity[1], 8.0f);
  EXPECT_EQ(c.rgb[0], 0xFF8000u);  // all colours <= 1: scaled from 0-1
  EXPECT_EQ(c.rgb[1], 0x0000FFu);
  writeBytes(path, "\xEF\xBB\xBFr g b x y z i\n10 20 30 1 2 3 4\n");  // with a UTF-8 BOM
  const PointCloud d = loadCloud(path);
  EXPECT_EQ(d.rgb[0], 0x0A141Eu);
  EXPECT_FLOAT_EQ(d.intensity[0], 4.0f);
  writeBytes(path, "//X,Y,Z,Intensity,R,G,B\n1,2,3,99,10,20,30\n");  // CloudCompare's commented header
  const PointCloud e = loadCloud(path);
  EXPECT_FLOAT_EQ(e.intensity[0], 99.0f);
  EXPECT_EQ(e.rgb[0], 0x0A141Eu);
}

TEST(TextIo, MalformedGarbageAndEmptyFilesAreRejected) {
  std::string sixteen = "# header comment\n";
  for (int i = 0; i < 15; ++i) sixteen += "1 2 3 4 5 6\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {sixteen + "1 2 3 4\n", "line 17: expected 6 numbers, found 4"},
      {"1 2 3\n1 2 abc\n", "line 2: column 3 is not a number"},
      {"1 2 3 -0.5 0.2 0.9\n", "line 1: colour value"},
      {"1 2 3 4 5\n", "5 columns and no header line"},
      {"a,b,c\n1,2,3\n", "line 1: neither numbers nor a header naming x, y and z"},
      {std::string("\x7f" "ELF\x02\x01\x01\0\0\0 garbage here\n", 23), "line 1: neither numbers nor a header"},
      {"", "contains no points"},
      {"# only\n\n// comments\n", "contains no points"}};
  for (std::size_t i = 0; i < cases.size(); ++i)
    expectRejected("bad_" + std::to_string(i) + ".txt", cases[i].first, cases[i].second);
}

TEST(TextIo, WriteReadRoundTripIsExactForEachDelimiter) {
  PointCloud c = makeCloud(200, true, true);
  c.points[3].setConstant(std::numeric_limits<float>::quiet_NaN());
  for (char d : {' ', ',', ';', '\t'}) {
    const std::string path = tempPath(std::string("rt_") + std::to_string(int(d)) + ".txt");
    writeTextCloud(c, path, d);
    expectSame(c, loadCloud(path), 0.0f);
  }
  const PointCloud xyzOnly = makeCloud(10, false, false);
  saveCloud(xyzOnly, tempPath("rt.csv"));
  const std::string text = readBytes(tempPath("rt.csv"));
  EXPECT_EQ(text.find("# x,y,z\n"), text.find('\n') + 1);  // second line: the column header comment
  expectSame(xyzOnly, loadCloud(tempPath("rt.csv")), 0.0f);
}

// A million lines round-trip exactly. (Their load time is a benchmark, not a
// test: BM_LoadTextCloud1M in tests/bench/bench_io.cpp.)
TEST(TextIo, MillionLinesRoundTrip) {
  const PointCloud c = makeCloud(1000000, false, true);
  const std::string path = tempPath("million.xyz");
  writeTextCloud(c, path);
  expectSame(c, loadCloud(path), 0.0f);
  fs::remove(path);
}

// ---------------------------------------------------------------- LAS

TEST(LasIo, RoundTripFormat0And2ThroughWriteLas) {
  for (bool colour : {false, true}) {
    const PointCloud c = makeCloud(1000, colour, true);
    const std::string path = tempPath(colour ? "rt2.las" : "rt0.las");
    writeLas(c, path, 0.001);
    const std::string bytes = readBytes(path);
    EXPECT_EQ(bytes[104], colour ? 2 : 0);
    EXPECT_EQ(bytes.size(), 227u + 1000u * (colour ? 26 : 20));
    const PointCloud back = loadCloud(path);
    expectSame(c, back, 0.0006f);
    double minX;
    std::memcpy(&minX, &bytes[187], 8);  // header min x = cloud minimum (the offset)
    const auto lo = std::min_element(c.points.begin(), c.points.end(), [](auto& p, auto& q) { return p.x() < q.x(); });
    EXPECT_NEAR(minX, lo->x(), 1e-9);
  }
}

TEST(LasIo, ReadsHandBuiltLas14Format6WithExtraBytesAndVlr) {
  const std::vector<LasPoint> pts = {{0, 0, 0, 5, 0, 0, 0}, {1500, -2500, 123, 65535, 0, 0, 0},
                                     {-1000, 1000, -100, 0, 0, 0, 0}};
  const std::string path = tempPath("f6.las");
  writeBytes(path, buildLas(4, 6, 30 + 6, pts, kScale, kOffset, 54));
  const PointCloud c = loadCloud(path);
  ASSERT_EQ(c.size(), 3u);
  // x = X * scale + offset per axis; float keeps ~1e-4 at these magnitudes.
  EXPECT_LT((c.points[0] - Eigen::Vector3f(1000, -2000, 50)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_LT((c.points[1] - Eigen::Vector3f(1001.5f, -2002.5f, 51.23f)).cwiseAbs().maxCoeff(), 2e-4f);
  EXPECT_LT((c.points[2] - Eigen::Vector3f(999, -1999, 49)).cwiseAbs().maxCoeff(), 1e-4f);
  ASSERT_TRUE(c.hasIntensity());
  EXPECT_FLOAT_EQ(c.intensity[1], 65535.0f);
  EXPECT_FALSE(c.hasColor());
}

TEST(LasIo, ReadsColourFormats7And3In16And8Bit) {
  writeBytes(tempPath("f7_16.las"), buildLas(4, 7, 36, {{1, 2, 3, 0, 65535, 32768, 256}, {4, 5, 6, 0, 0, 0, 0}},
                                             kScale, kOffset));
  writeBytes(tempPath("f7_8.las"), buildLas(4, 7, 40, {{1, 2, 3, 9, 200, 100, 50}}, kScale, kOffset));
  writeBytes(tempPath("f3.las"), buildLas(3, 3, 40, {{10, 20, 30, 7, 255, 0, 255}}, kScale, kOffset));
  const PointCloud wide = loadCloud(tempPath("f7_16.las")), f3 = loadCloud(tempPath("f3.las"));
  ASSERT_TRUE(wide.hasColor());
  EXPECT_EQ(wide.rgb[0], 0xFF8001u);  // 16-bit values: top byte
  EXPECT_FALSE(wide.hasIntensity());  // all zero: not recorded
  EXPECT_EQ(loadCloud(tempPath("f7_8.las")).rgb[0], 0xC86432u);  // all <= 255: used as is
  EXPECT_NEAR(f3.points[0].y(), -1999.98f, 1e-3);
  EXPECT_EQ(f3.rgb[0], 0xFF00FFu);
  EXPECT_FLOAT_EQ(f3.intensity[0], 7.0f);
}

TEST(LasIo, CorruptFilesAreRejected) {
  const std::vector<LasPoint> pts(10, LasPoint{1, 2, 3, 4, 0, 0, 0});
  const std::string good = buildLas(2, 1, 28, pts, kScale, kOffset);
  auto patched = [&](std::size_t at, const std::string& bytes) { return good.substr(0, at) + bytes + good.substr(at + bytes.size()); };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {good.substr(0, good.size() - 30), "truncated: expected 280 bytes of point data (10 points of 28 bytes), found 250"},
      {patched(0, "LASX"), "not a LAS file"},
      {buildLas(2, 1, 20, pts, kScale, kOffset), "point record length 20 is shorter than the 28 bytes"},
      {patched(25, "\x09"), "unsupported LAS version 1.9"},
      {patched(104, "\x2a"), "invalid point data format 42"},
      {patched(96, std::string("\x10\0\0\0", 4)), "invalid offset to point data 16"},
      {patched(94, std::string("\x10\0", 2)), "invalid header size 16"},
      {patched(131, std::string(8, '\0')), "invalid x scale"},
      {buildLas(2, 0, 20, {}, kScale, kOffset), "contains no points"},
      {"", "empty file"},
      {good.substr(0, 100), "truncated: the LAS header needs 227 bytes"}};
  for (std::size_t i = 0; i < cases.size(); ++i)
    expectRejected("corrupt_" + std::to_string(i) + ".las", cases[i].first, cases[i].second);
}

TEST(LasIo, LazIsRefusedWithConversionAdvice) {
  std::string bytes = buildLas(2, 1, 28, std::vector<LasPoint>(3, LasPoint{1, 2, 3, 4, 0, 0, 0}), kScale, kOffset);
  bytes[104] = static_cast<char>(1 | 0x80);  // LASzip's compression bit
  for (const char* name : {"fake.laz", "compressed_inside.las", "FAKE.LAZ"})
    expectRejected(name, bytes, "LAZ-compressed LAS (point format byte 129 has the compression bit set), which "
                                "OrchardLab cannot decode; convert it first, e.g. `laszip -i in.laz -o out.las` "
                                "(LAStools) or `pdal translate in.laz out.las` (PDAL), or convert it to PCD");
}

TEST(LasIo, WriteLasRejectsBadInput) {
  const std::string path = tempPath("bad_write.las");
  expectIoError([&] { writeLas(PointCloud{}, path); }, path, "no points");
  PointCloud far = makeCloud(2, false, false), nan = makeCloud(1, false, false);
  far.points[1].x() = 1e7f;
  expectIoError([&] { writeLas(far, path, 0.0001); }, path, "use a coarser scale");
  nan.points[0].setConstant(std::numeric_limits<float>::quiet_NaN());
  expectIoError([&] { writeLas(nan, path); }, path, "no finite points");
  EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------------- dispatch

TEST(CloudIo, UnknownExtensionMissingFileAndDirectoryAreReported) {
  expectRejected("cloud.e57", "x", "unsupported file type '.e57'; supported: .pcd .ply .xyz .txt .csv .las .laz");
  expectRejected("noext", "1 2 3\n", "unsupported file type");
  expectIoError([&] { saveCloud(makeCloud(3, false, false), tempPath("c.e57")); }, tempPath("c.e57"), "supported");
  expectIoError([&] { loadCloud(tempPath("absent.pcd")); }, tempPath("absent.pcd"), "cannot open file");
  fs::create_directories(tempPath("folder.las"));
  expectIoError([&] { loadCloud(tempPath("folder.las")); }, tempPath("folder.las"), "directory");
  const std::string nowhere = tempPath("no_such_dir/out.pcd");
  expectIoError([&] { saveCloud(makeCloud(3, false, false), nowhere); }, nowhere, "cannot");
}

TEST(CloudIo, SaveCloudRoundTripsEveryFormatByExtension) {
  const PointCloud c = makeCloud(64, true, true);
  for (const char* name : {"all.pcd", "all.ply", "all.xyz", "all.txt", "all.csv", "all.las", "ALL.PCD"}) {
    saveCloud(c, tempPath(name));
    const PointCloud back = loadCloud(tempPath(name));
    expectSame(c, back, std::string(name) == "all.las" ? 1e-4f : 0.0f);
    EXPECT_EQ(back.source, tempPath(name));
  }
  expectIoError([&] { saveCloud(c, tempPath("out.laz")); }, tempPath("out.laz"), "cannot write LAZ");
  PointCloud bad = c;
  bad.rgb.pop_back();
  expectIoError([&] { saveCloud(bad, tempPath("bad.pcd")); }, tempPath("bad.pcd"), "63 colours");
}
