// LAS reader and writer (ASPRS LAS 1.0-1.4), written here because Debian 12
// ships no LAS library (libLAS/PDAL/LASlib are absent or too heavy for core).
// Every header field is read by byte offset with explicit little-endian
// decoding, so the code does not depend on struct packing or host byte order,
// and every length is checked against the file size before it is trusted.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/input_limits.h"
#include "io/cloud_io.h"

#ifndef ORCHARD_VERSION
#define ORCHARD_VERSION "dev"
#endif

namespace orchard {
namespace {

// Public header block sizes and field offsets (LAS 1.4 R15, table 3).
constexpr std::size_t kHeader12 = 227;    // LAS 1.0-1.2 header size
constexpr std::size_t kHeader14 = 375;    // LAS 1.4 header size
constexpr std::size_t kOffHeaderSize = 94;
constexpr std::size_t kOffPointOffset = 96;
constexpr std::size_t kOffFormat = 104;
constexpr std::size_t kOffRecordLength = 105;
constexpr std::size_t kOffLegacyCount = 107;
constexpr std::size_t kOffByReturn = 111;
constexpr std::size_t kOffScale = 131;
constexpr std::size_t kOffOffset = 155;
constexpr std::size_t kOffBounds = 179;
constexpr std::size_t kOffCount64 = 247;  // LAS 1.4 only

std::uint16_t u16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t u64(const unsigned char* p) {
  return static_cast<std::uint64_t>(u32(p)) | (static_cast<std::uint64_t>(u32(p + 4)) << 32);
}
double f64(const unsigned char* p) {
  const std::uint64_t bits = u64(p);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

void put16(std::string& s, std::size_t at, std::uint16_t v) {
  s[at] = static_cast<char>(v & 0xFF);
  s[at + 1] = static_cast<char>(v >> 8);
}
void put32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
void putF64(std::string& s, std::size_t at, double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  for (int i = 0; i < 8; ++i) s[at + i] = static_cast<char>((bits >> (8 * i)) & 0xFF);
}

// Minimum record length and RGB position of each point data record format.
// XYZ (3 x int32 at 0) and intensity (uint16 at 12) sit at the same place in
// all of them; formats 4, 5, 9, 10 only add waveform data, which is ignored.
struct FormatLayout {
  std::uint16_t minLength;
  int rgbOffset;  // -1: no colour in this format
};
constexpr FormatLayout kLayouts[] = {
    {20, -1}, {28, -1}, {26, 20}, {34, 28}, {57, -1}, {63, 28},  // legacy 0-5
    {30, -1}, {36, 30}, {38, 30}, {59, -1}, {67, 30},            // LAS 1.4 6-10
};
constexpr int kFormatCount = static_cast<int>(sizeof kLayouts / sizeof kLayouts[0]);

std::string lazAdvice(int formatByte) {
  return "LAZ-compressed LAS (point format byte " + std::to_string(formatByte) +
         " has the compression bit set), which OrchardLab cannot decode; convert it "
         "first, e.g. `laszip -i in.laz -o out.las` (LAStools) or `pdal translate in.laz "
         "out.las` (PDAL), or convert it to PCD";
}

}  // namespace

PointCloud readLas(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path, "cannot open file");
  const std::streamoff endPos = in.tellg();
  if (endPos < 0) throw IoError(path, "cannot determine the file size");
  const auto fileSize = static_cast<std::uint64_t>(endPos);
  if (fileSize == 0) throw IoError(path, "empty file (0 bytes): not a LAS file");

  unsigned char h[kHeader14] = {};
  const auto headBytes = static_cast<std::streamsize>(std::min<std::uint64_t>(fileSize, kHeader14));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(h), headBytes))
    throw IoError(path, "cannot read the LAS header");
  if (fileSize < 4 || std::memcmp(h, "LASF", 4) != 0)
    throw IoError(path, "not a LAS file: the signature is not \"LASF\"");
  if (fileSize < kHeader12)
    throw IoError(path, "truncated: the LAS header needs " + std::to_string(kHeader12) +
                            " bytes, the file has " + std::to_string(fileSize));

  const int major = h[24], minor = h[25];
  // Checked before the version: LAZ files are LAS 1.x too, and the advice to
  // convert is the useful message for them.
  const int formatByte = h[kOffFormat];
  // LASzip marks compression with bit 7 (and bit 6 in some writers) on one
  // of the formats 0-10; anything else in that byte is simply invalid.
  if ((formatByte & 0xC0) && (formatByte & 0x3F) < kFormatCount) throw IoError(path, lazAdvice(formatByte));
  if (major != 1 || minor > 4)
    throw IoError(path, "unsupported LAS version " + std::to_string(major) + "." +
                            std::to_string(minor) + " (supported: 1.0 to 1.4)");

  const std::uint16_t headerSize = u16(h + kOffHeaderSize);
  const std::uint32_t pointOffset = u32(h + kOffPointOffset);
  const std::uint16_t recordLength = u16(h + kOffRecordLength);
  if (headerSize < kHeader12)
    throw IoError(path, "invalid header size " + std::to_string(headerSize) +
                            " (a LAS header has at least 227 bytes)");
  if (headerSize > fileSize)
    throw IoError(path, "truncated: the header declares " + std::to_string(headerSize) +
                            " bytes, the file has " + std::to_string(fileSize));
  if (pointOffset < headerSize)
    throw IoError(path, "invalid offset to point data " + std::to_string(pointOffset) +
                            ": it lies inside the " + std::to_string(headerSize) + "-byte header");
  if (formatByte >= kFormatCount)
    throw IoError(path, "invalid point data format " + std::to_string(formatByte) +
                            " (LAS defines formats 0 to 10)");
  const FormatLayout layout = kLayouts[formatByte];
  if (recordLength < layout.minLength)
    throw IoError(path, "point record length " + std::to_string(recordLength) +
                            " is shorter than the " + std::to_string(layout.minLength) +
                            " bytes point format " + std::to_string(formatByte) + " needs");

  // LAS 1.4 moved the count to 64 bits; the legacy field is 0 for formats 6-10
  // and for counts above 2^32, and may be left stale by some writers.
  std::uint64_t count = u32(h + kOffLegacyCount);
  if (minor >= 4 && headerSize >= kOffCount64 + 8) {
    const std::uint64_t count64 = u64(h + kOffCount64);
    if (count64 != 0) count = count64;
  }
  if (count == 0) throw IoError(path, "contains no points (the header's point count is 0)");

  double scale[3], offset[3];
  for (int a = 0; a < 3; ++a) {
    scale[a] = f64(h + kOffScale + 8 * a);
    offset[a] = f64(h + kOffOffset + 8 * a);
    if (!std::isfinite(scale[a]) || scale[a] == 0.0 || !std::isfinite(offset[a]))
      throw IoError(path, std::string("invalid ") + "xyz"[a] + " scale or offset in the header (scale " +
                              std::to_string(scale[a]) + ", offset " + std::to_string(offset[a]) + ")");
  }

  // Compare by division so a huge declared count cannot overflow the product.
  const std::uint64_t available = fileSize > pointOffset ? fileSize - pointOffset : 0;
  if (count > available / recordLength) {
    const std::string expected =
        count <= std::numeric_limits<std::uint64_t>::max() / recordLength
            ? std::to_string(count * recordLength)
            : std::to_string(count) + " x " + std::to_string(recordLength);
    throw IoError(path, "truncated: expected " + expected + " bytes of point data (" +
                            std::to_string(count) + " points of " + std::to_string(recordLength) +
                            " bytes), found " + std::to_string(available));
  }

  // The decoded cloud: point, intensity, 16-bit colour, packed colour.
  checkReaderAllocation(path, count * (sizeof(Eigen::Vector3f) + 2 + (layout.rgbOffset >= 0 ? 10 : 0)),
                        std::to_string(count) + " points");
  const auto n = static_cast<std::size_t>(count);
  PointCloud cloud;
  cloud.points.resize(n);
  cloud.intensity.resize(n);
  std::vector<std::uint16_t> rgb16;
  if (layout.rgbOffset >= 0) rgb16.resize(3 * n);
  bool anyIntensity = false;
  std::uint16_t maxColour = 0;

  // Stream the records in blocks: a LAS file can be larger than memory would
  // comfortably hold twice (raw bytes + decoded cloud).
  // Blocks of about 4 MB whatever the record length (up to 65,535 bytes with
  // extra bytes), and never more than the file's points.
  const std::size_t kBlock = std::min<std::size_t>(n, std::max<std::size_t>(1, (4u << 20) / recordLength));
  std::vector<unsigned char> buf(kBlock * recordLength);
  in.seekg(static_cast<std::streamoff>(pointOffset));
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t m = std::min(kBlock, n - first);
    if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(m * recordLength)))
      throw IoError(path, "truncated: the file ended while reading point " + std::to_string(first));
    for (std::size_t k = 0; k < m; ++k) {
      const unsigned char* r = buf.data() + k * recordLength;
      const std::size_t i = first + k;
      // int * scale + offset in double, then float (see the precision note in cloud_io.h).
      cloud.points[i] = Eigen::Vector3f(
          static_cast<float>(static_cast<std::int32_t>(u32(r)) * scale[0] + offset[0]),
          static_cast<float>(static_cast<std::int32_t>(u32(r + 4)) * scale[1] + offset[1]),
          static_cast<float>(static_cast<std::int32_t>(u32(r + 8)) * scale[2] + offset[2]));
      const std::uint16_t inten = u16(r + 12);
      anyIntensity |= inten != 0;
      cloud.intensity[i] = inten;
      if (layout.rgbOffset >= 0) {
        for (int c = 0; c < 3; ++c) {
          const std::uint16_t v = u16(r + layout.rgbOffset + 2 * c);
          rgb16[3 * i + c] = v;
          maxColour = std::max(maxColour, v);
        }
      }
    }
  }

  // Writers that do not record intensity or colour leave zeros; an all-zero
  // channel carries no information, so it is dropped rather than shown black.
  if (!anyIntensity) cloud.intensity.clear();
  if (maxColour > 0) {
    // The spec says 16-bit colour, but many writers store 8-bit values as is.
    const int shift = maxColour > 255 ? 8 : 0;
    cloud.rgb.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      cloud.rgb[i] = (static_cast<std::uint32_t>(rgb16[3 * i] >> shift) << 16) |
                     (static_cast<std::uint32_t>(rgb16[3 * i + 1] >> shift) << 8) |
                     static_cast<std::uint32_t>(rgb16[3 * i + 2] >> shift);
  }
  cloud.setUnorganized();
  cloud.source = path;
  return cloud;
}

void writeLas(const PointCloud& cloud, const std::string& path, double scale) {
  checkWritable(cloud, path);
  if (!std::isfinite(scale) || scale <= 0.0)
    throw IoError(path, "invalid LAS scale " + std::to_string(scale) + " (must be > 0)");

  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
  }
  std::size_t n = 0;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    ++n;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<double>(p[a]));
      hi[a] = std::max(hi[a], static_cast<double>(p[a]));
    }
  }
  if (n == 0) throw IoError(path, "nothing to write: the cloud has no finite points");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw IoError(path, "too many points for LAS 1.2 (" + std::to_string(n) + ")");
  for (int a = 0; a < 3; ++a) {
    if ((hi[a] - lo[a]) / scale > std::numeric_limits<std::int32_t>::max())
      throw IoError(path, std::string("the ") + "xyz"[a] + " extent of " + std::to_string(hi[a] - lo[a]) +
                              " m does not fit LAS 32-bit integers at scale " + std::to_string(scale) +
                              "; use a coarser scale");
  }

  const bool colour = cloud.hasColor();
  const std::uint16_t recordLength = colour ? 26 : 20;  // format 2 : format 0
  std::string out(kHeader12 + n * recordLength, '\0');
  std::memcpy(&out[0], "LASF", 4);
  out[24] = 1;
  out[25] = 2;
  const std::string system = "OrchardLab", software = std::string("OrchardLab ") + ORCHARD_VERSION;
  std::memcpy(&out[26], system.data(), std::min<std::size_t>(system.size(), 31));
  std::memcpy(&out[58], software.data(), std::min<std::size_t>(software.size(), 31));
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  put16(out, 90, static_cast<std::uint16_t>(tm.tm_yday + 1));
  put16(out, 92, static_cast<std::uint16_t>(tm.tm_year + 1900));
  put16(out, kOffHeaderSize, kHeader12);
  put32(out, kOffPointOffset, kHeader12);  // no VLRs follow the header
  out[kOffFormat] = static_cast<char>(colour ? 2 : 0);
  put16(out, kOffRecordLength, recordLength);
  put32(out, kOffLegacyCount, static_cast<std::uint32_t>(n));
  put32(out, kOffByReturn, static_cast<std::uint32_t>(n));  // all points are first returns

  std::int32_t qlo[3], qhi[3];
  for (int a = 0; a < 3; ++a) {
    qlo[a] = std::numeric_limits<std::int32_t>::max();
    qhi[a] = std::numeric_limits<std::int32_t>::min();
  }
  std::size_t at = kHeader12;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!p.allFinite()) continue;
    for (int a = 0; a < 3; ++a) {
      const auto q = static_cast<std::int32_t>(std::llround((p[a] - lo[a]) / scale));
      qlo[a] = std::min(qlo[a], q);
      qhi[a] = std::max(qhi[a], q);
      put32(out, at + 4 * a, static_cast<std::uint32_t>(q));
    }
    if (cloud.hasIntensity()) {
      const float v = cloud.intensity[i];
      const double clamped = std::isfinite(v) ? std::min(65535.0, std::max(0.0, std::round(static_cast<double>(v)))) : 0.0;
      put16(out, at + 12, static_cast<std::uint16_t>(clamped));
    }
    out[at + 14] = 0x09;  // return 1 of 1
    if (colour) {
      // 8 -> 16 bit by *257 so 255 maps to 65535 and readLas's >>8 restores it.
      const std::uint32_t c = cloud.rgb[i];
      put16(out, at + 20, static_cast<std::uint16_t>(((c >> 16) & 0xFF) * 257));
      put16(out, at + 22, static_cast<std::uint16_t>(((c >> 8) & 0xFF) * 257));
      put16(out, at + 24, static_cast<std::uint16_t>((c & 0xFF) * 257));
    }
    at += recordLength;
  }
  for (int a = 0; a < 3; ++a) {
    putF64(out, kOffScale + 8 * a, scale);
    putF64(out, kOffOffset + 8 * a, lo[a]);
    // Bounds of the stored (quantised) coordinates, as readers recompute them.
    putF64(out, kOffBounds + 16 * a, qhi[a] * scale + lo[a]);
    putF64(out, kOffBounds + 16 * a + 8, qlo[a] * scale + lo[a]);
  }
  writeFileAtomically(path, out);
}

}  // namespace orchard
