// Format dispatch by file extension and the checks every format shares. The
// decoders live in pcl_formats.cpp (PCD, PLY), text_cloud.cpp and
// las_reader.cpp; the PCD/PLY header checks in header_checks.cpp.
#include "io/cloud_io.h"
#include "io/bag/bag_frames.h"


#include <algorithm>
#include <cctype>
#include <filesystem>

#include "framework/errors.h"
#include "framework/input_limits.h"

namespace orchard {
namespace {

// Lower-case extension including the dot; "" when the name has none. Only the
// file name is looked at, so a dot in a folder name is not an extension.
std::string extensionOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string supportedList() {
  std::string s;
  for (const auto& e : supportedCloudExtensions()) s += (s.empty() ? "" : " ") + e;
  return s;
}

// Guards the invariants every consumer relies on, whatever the reader did.
void finish(PointCloud& cloud, const std::string& path) {
  if (cloud.points.empty()) throw IoError(path, "contains no points");
  if ((!cloud.rgb.empty() && cloud.rgb.size() != cloud.points.size()) ||
      (!cloud.intensity.empty() && cloud.intensity.size() != cloud.points.size()))
    throw IoError(path, "internal error: attribute arrays do not match the point count");
  if (cloud.height <= 1 ||
      static_cast<std::uint64_t>(cloud.width) * cloud.height != cloud.points.size())
    cloud.setUnorganized();
  cloud.source = path;
}

}  // namespace

const std::vector<std::string>& supportedCloudExtensions() {
  static const std::vector<std::string> exts = {".pcd", ".ply", ".xyz", ".txt",
                                                ".csv", ".las", ".laz"};
  return exts;
}

void checkWritable(const PointCloud& cloud, const std::string& path) {
  if (cloud.points.empty()) throw IoError(path, "nothing to write: the cloud has no points");
  if (!cloud.rgb.empty() && cloud.rgb.size() != cloud.points.size())
    throw IoError(path, "cannot write: " + std::to_string(cloud.points.size()) + " points but " +
                            std::to_string(cloud.rgb.size()) + " colours");
  if (!cloud.intensity.empty() && cloud.intensity.size() != cloud.points.size())
    throw IoError(path, "cannot write: " + std::to_string(cloud.points.size()) + " points but " +
                            std::to_string(cloud.intensity.size()) + " intensities");
}

PointCloud loadCloud(const std::string& path) {
  if (bag::isBagFrameRef(path)) return bag::readBagCloud(path);  // a PointCloud2 of a recording
  const std::string ext = extensionOf(path);
  const auto& known = supportedCloudExtensions();
  if (std::find(known.begin(), known.end(), ext) == known.end())
    throw IoError(path, "unsupported file type '" + ext + "'; supported: " + supportedList());
  requireRegularFile(path);

  PointCloud cloud;
  if (ext == ".pcd") {
    cloud = readPcd(path);
  } else if (ext == ".ply") {
    cloud = readPly(path);
  } else if (ext == ".las" || ext == ".laz") {
    // readLas refuses compressed data itself, so a .las that is really LAZ gets
    // the same conversion advice, and a mis-named uncompressed .laz still loads.
    cloud = readLas(path);
  } else {
    // A text line (~25 bytes) becomes a point of 12-20 bytes: the decoded
    // cloud takes about the file's size, which must fit the budget.
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec) checkReaderAllocation(path, bytes, "a text cloud of " + std::to_string(bytes) + " bytes");
    cloud = readTextCloud(path);
  }
  finish(cloud, path);
  return cloud;
}

void saveCloud(const PointCloud& cloud, const std::string& path) {
  const std::string ext = extensionOf(path);
  checkWritable(cloud, path);
  if (ext == ".pcd") {
    savePcd(cloud, path, "binary");
  } else if (ext == ".ply") {
    savePly(cloud, path, true);
  } else if (ext == ".xyz" || ext == ".txt") {
    writeTextCloud(cloud, path, ' ');
  } else if (ext == ".csv") {
    writeTextCloud(cloud, path, ',');
  } else if (ext == ".las") {
    writeLas(cloud, path);
  } else if (ext == ".laz") {
    throw IoError(path, "cannot write LAZ (compressed LAS); save as .las and compress it with "
                        "LAStools, e.g. `laszip -i out.las -o out.laz`");
  } else {
    throw IoError(path, "unsupported file type '" + ext +
                            "' for saving; supported: .pcd .ply .xyz .txt .csv .las");
  }
}

}  // namespace orchard
