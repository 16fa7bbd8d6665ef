// PCD and PLY through PCL. PCL headers stay in this file so the rest of core
// (and the GUI) compiles without them. PCL is trusted to decode, not to
// validate: every file first passes checkPcdFile / checkPlyFile (cloud_io.cpp),
// and what PCL returns is bounds-checked again before it is converted.
#include <unistd.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"

namespace orchard {
namespace {

using Field = pcl::PCLPointField;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t fieldTypeSize(std::uint8_t t) {
  switch (t) {
    case Field::INT8: case Field::UINT8: return 1;
    case Field::INT16: case Field::UINT16: return 2;
    case Field::INT32: case Field::UINT32: case Field::FLOAT32: return 4;
    case Field::INT64: case Field::UINT64: case Field::FLOAT64: return 8;
    default: return 0;
  }
}

// Calls fn(index, value) for every point, decoding the field's type once per
// field rather than once per value.
template <typename T, typename Fn>
void eachAs(const pcl::PCLPointCloud2& c, std::uint32_t offset, Fn&& fn) {
  std::size_t i = 0;
  for (std::uint32_t r = 0; r < c.height; ++r) {
    const std::uint8_t* row = c.data.data() + static_cast<std::size_t>(r) * c.row_step + offset;
    for (std::uint32_t col = 0; col < c.width; ++col, ++i) {
      T v;
      std::memcpy(&v, row + static_cast<std::size_t>(col) * c.point_step, sizeof v);
      fn(i, v);
    }
  }
}

template <typename Fn>
void eachValue(const pcl::PCLPointCloud2& c, const Field& f, Fn&& fn) {
  auto as = [&](auto tag) {
    using T = decltype(tag);
    eachAs<T>(c, f.offset, [&](std::size_t i, T v) { fn(i, static_cast<double>(v)); });
  };
  switch (f.datatype) {
    case Field::INT8: as(std::int8_t{}); break;
    case Field::UINT8: as(std::uint8_t{}); break;
    case Field::INT16: as(std::int16_t{}); break;
    case Field::UINT16: as(std::uint16_t{}); break;
    case Field::INT32: as(std::int32_t{}); break;
    case Field::UINT32: as(std::uint32_t{}); break;
    case Field::INT64: as(std::int64_t{}); break;
    case Field::UINT64: as(std::uint64_t{}); break;
    case Field::FLOAT32: as(float{}); break;
    case Field::FLOAT64: as(double{}); break;
    default: break;
  }
}

// Keeps x y z, packed colour and intensity; the other fields are dropped.
PointCloud fromPcl(const pcl::PCLPointCloud2& c, const std::string& path) {
  const std::uint64_t n = static_cast<std::uint64_t>(c.width) * c.height;
  if (n == 0) throw IoError(path, "contains no points");
  if (c.row_step < static_cast<std::uint64_t>(c.width) * c.point_step ||
      c.data.size() < static_cast<std::uint64_t>(c.height) * c.row_step)
    throw IoError(path, "PCL returned less point data than the header declares (corrupt file?)");
  const Field* named[7] = {};  // x y z rgb red green blue; intensity separately
  const Field* intensity = nullptr;
  int intensityRank = 99;
  for (const auto& f : c.fields) {
    if (fieldTypeSize(f.datatype) == 0 || f.offset + fieldTypeSize(f.datatype) > c.point_step) continue;
    const std::string name = lower(f.name);
    const char* keys[7] = {"x", "y", "z", "rgb", "r", "g", "b"};
    for (int k = 0; k < 7; ++k)
      if (name == keys[k] && !named[k]) named[k] = &f;
    if (name == "rgba" && !named[3]) named[3] = &f;
    if (name == "red") named[4] = &f;
    if (name == "green") named[5] = &f;
    if (name == "blue") named[6] = &f;
    const char* inames[] = {"intensity", "scalar_intensity", "i", "reflectance"};
    for (int k = 0; k < 4; ++k)
      if (name == inames[k] && k < intensityRank) { intensity = &f; intensityRank = k; }
  }
  for (int k = 0; k < 3; ++k)
    if (!named[k]) throw IoError(path, std::string("has no usable '") + "xyz"[k] + "' field");

  PointCloud cloud;
  cloud.points.resize(n);
  for (int k = 0; k < 3; ++k)
    eachValue(c, *named[k], [&](std::size_t i, double v) { cloud.points[i][k] = static_cast<float>(v); });
  for (auto& p : cloud.points)
    if (!p.allFinite()) p.setConstant(std::numeric_limits<float>::quiet_NaN());

  if (named[3] && fieldTypeSize(named[3]->datatype) == 4) {
    // PCL packs colour as the bits of a float or uint32 (0xAARRGGBB).
    cloud.rgb.resize(n);
    eachAs<std::uint32_t>(c, named[3]->offset, [&](std::size_t i, std::uint32_t v) { cloud.rgb[i] = v & 0xFFFFFF; });
  } else if (named[4] && named[5] && named[6]) {
    cloud.rgb.assign(n, 0);
    for (int k = 0; k < 3; ++k)
      eachValue(c, *named[4 + k], [&](std::size_t i, double v) {
        const auto b = std::isfinite(v) ? static_cast<std::uint32_t>(std::clamp(std::lround(v), 0L, 255L)) : 0u;
        cloud.rgb[i] |= b << (16 - 8 * k);
      });
  }
  if (intensity) {
    cloud.intensity.resize(n);
    eachValue(c, *intensity, [&](std::size_t i, double v) { cloud.intensity[i] = static_cast<float>(v); });
  }
  cloud.width = c.width;
  cloud.height = c.height;
  if (cloud.height <= 1) cloud.setUnorganized();
  cloud.source = path;
  return cloud;
}

pcl::PCLPointCloud2 toPcl(const PointCloud& cloud) {
  pcl::PCLPointCloud2 c;
  auto add = [&](const char* name, std::uint8_t type) {
    Field f;
    f.name = name;
    f.offset = c.point_step;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
    c.point_step += 4;
  };
  add("x", Field::FLOAT32);
  add("y", Field::FLOAT32);
  add("z", Field::FLOAT32);
  if (cloud.hasColor()) add("rgba", Field::UINT32);
  if (cloud.hasIntensity()) add("intensity", Field::FLOAT32);
  const bool organized = cloud.height > 1 &&
                         static_cast<std::uint64_t>(cloud.width) * cloud.height == cloud.size();
  c.width = organized ? cloud.width : static_cast<std::uint32_t>(cloud.size());
  c.height = organized ? cloud.height : 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = cloud.countFinite() == cloud.size();
  c.data.resize(static_cast<std::size_t>(c.point_step) * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* p = c.data.data() + i * c.point_step;
    std::memcpy(p, cloud.points[i].data(), 12);
    std::size_t at = 12;
    if (cloud.hasColor()) {
      const std::uint32_t v = 0xFF000000u | cloud.rgb[i];
      std::memcpy(p + at, &v, 4);
      at += 4;
    }
    if (cloud.hasIntensity()) std::memcpy(p + at, &cloud.intensity[i], 4);
  }
  return c;
}

}  // namespace

namespace {

// PCL prints its own lines ("[pcl::PCDReader::read] ...") before our one
// clear error; the user should see only ours. Process-wide, set once.
void silencePcl() {
  static const bool silenced = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)silenced;
}

// PCD and PLY readers share PCL's FileReader interface; only the names differ.
PointCloud readWithPcl(pcl::FileReader&& reader, const std::string& path, const char* format, const char* part) {
  silencePcl();
  pcl::PCLPointCloud2 c;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  try {
    rc = reader.read(path, c, origin, orientation, version);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("PCL could not read the ") + format + " file: " + e.what());
  }
  if (rc < 0) throw IoError(path, std::string("PCL could not read the ") + format + " file (corrupt " + part + "?)");
  return fromPcl(c, path);
}

}  // namespace

PointCloud readPcd(const std::string& path) {
  checkPcdFile(path);
  return readWithPcl(pcl::PCDReader(), path, "PCD", "point data");
}

PointCloud readPly(const std::string& path) {
  checkPlyFile(path);
  return readWithPcl(pcl::PLYReader(), path, "PLY", "vertex data");
}

void savePcd(const PointCloud& cloud, const std::string& path, const std::string& encoding) {
  checkWritable(cloud, path);
  if (encoding != "ascii" && encoding != "binary" && encoding != "binary_compressed")
    throw IoError(path, "unknown PCD encoding '" + encoding + "' (ascii, binary, binary_compressed)");
  const pcl::PCLPointCloud2 c = toPcl(cloud);
  // PCL writes only to a file name: it writes a private temporary (the
  // system's temp folder, so a FIFO or /dev/null target never gets a
  // neighbour), whose bytes then go out through writeFileAtomically, which
  // knows how to replace a file, follow a symlink or feed a pipe.
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  const std::filesystem::path tmpDir = std::filesystem::temp_directory_path(ec);
  const std::string tmp = ((ec ? std::filesystem::path("/tmp") : tmpDir) /
                           ("orchardlab-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".pcd"))
                              .string();
  struct RemoveOnExit {
    const std::string& file;
    ~RemoveOnExit() { std::remove(file.c_str()); }
  } cleanup{tmp};
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  silencePcl();
  try {
    pcl::PCDWriter w;
    if (encoding == "ascii") rc = w.writeASCII(tmp, c, origin, orientation, 9);
    else if (encoding == "binary") rc = w.writeBinary(tmp, c, origin, orientation);
    else rc = w.writeBinaryCompressed(tmp, c, origin, orientation);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot write PCD: ") + e.what());
  }
  if (rc != 0) throw IoError(path, "cannot write the PCD data (temporary folder " + tmp + " not writable?)");
  // Re-reading the header checks PCL's output, and gives the end of the point
  // data: PCL pads binary files with up to a page of zeros, which is cut off.
  std::uint64_t end = 0;
  try {
    end = checkPcdFile(tmp);
  } catch (const IoError& e) {
    throw IoError(path, std::string("PCL wrote an invalid PCD file: ") + e.what());
  }
  std::string bytes = readFile(tmp);
  bytes.resize(std::min<std::uint64_t>(bytes.size(), end));
  writeFileAtomically(path, bytes);
}

void savePly(const PointCloud& cloud, const std::string& path, bool binary) {
  checkWritable(cloud, path);
  std::ostringstream out;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment written by OrchardLab\n"
      << "element vertex " << cloud.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (cloud.hasColor()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (cloud.hasIntensity()) out << "property float intensity\n";
  out << "end_header\n";
  std::string s = out.str();
  const std::size_t record = 12 + (cloud.hasColor() ? 3 : 0) + (cloud.hasIntensity() ? 4 : 0);
  s.reserve(s.size() + cloud.size() * (binary ? record : 48));
  char buf[64];
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    const std::uint32_t c = cloud.hasColor() ? cloud.rgb[i] : 0;
    const unsigned char rgb[3] = {static_cast<unsigned char>(c >> 16), static_cast<unsigned char>(c >> 8),
                                  static_cast<unsigned char>(c)};
    if (binary) {
      // Little-endian host assumed (x86-64/arm64), matching the declared format.
      s.append(reinterpret_cast<const char*>(p.data()), 12);
      if (cloud.hasColor()) s.append(reinterpret_cast<const char*>(rgb), 3);
      if (cloud.hasIntensity()) s.append(reinterpret_cast<const char*>(&cloud.intensity[i]), 4);
      continue;
    }
    int len = std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", p.x(), p.y(), p.z());
    s.append(buf, static_cast<std::size_t>(len));
    if (cloud.hasColor()) {
      len = std::snprintf(buf, sizeof buf, " %u %u %u", rgb[0], rgb[1], rgb[2]);
      s.append(buf, static_cast<std::size_t>(len));
    }
    if (cloud.hasIntensity()) {
      len = std::snprintf(buf, sizeof buf, " %.9g", cloud.intensity[i]);
      s.append(buf, static_cast<std::size_t>(len));
    }
    s += '\n';
  }
  writeFileAtomically(path, s);
}

}  // namespace orchard
