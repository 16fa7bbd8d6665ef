#pragma once
// Reading and writing point clouds. The format is chosen by the file extension
// (case-insensitive):
//   .pcd            PCL, ascii / binary / binary_compressed (via PCL)
//   .ply            ascii / binary (via PCL)
//   .xyz .txt .csv  text: delimiter (space, tab, comma, semicolon) and an optional
//                   header line are detected; columns x y z [r g b] [intensity],
//                   or named by the header (x,y,z,r,g,b,red,green,blue,intensity,i)
//   .las            LAS 1.0-1.4, point formats 0-10 (XYZ, intensity, RGB where the
//                   format has it), scale and offset applied
//   .laz            refused: compressed LAS; the message says how to convert it
// Organized PCD clouds keep width and height. Every failure throws IoError with
// the file name and the problem; nothing here crashes on bad input.
//
// Precision: coordinates are stored as float. LAS (and text) files often carry
// georeferenced coordinates (UTM: ~10^5..10^7 m); float keeps ~7 significant
// digits, so such clouds lose centimetres to decimetres. No offset is removed:
// the cloud keeps the file's coordinates so results stay in the file's frame.
#include <cstdint>
#include <string>
#include <vector>

#include "framework/cloud.h"

namespace orchard {

PointCloud loadCloud(const std::string& path);
// Writes by extension (.pcd binary, .ply binary, .xyz/.txt/.csv, .las); atomic.
void saveCloud(const PointCloud& cloud, const std::string& path);

// Extensions loadCloud accepts, lower case with the dot (".pcd", ...), for
// messages and file dialogs. ".laz" is listed: it is recognised, then refused.
const std::vector<std::string>& supportedCloudExtensions();

// Throws IoError(path, ...) when the cloud cannot be written: no points, or
// rgb/intensity arrays whose length differs from the number of points.
void checkWritable(const PointCloud& cloud, const std::string& path);

// Pre-flight checks for the formats PCL decodes. PCL trusts headers: it maps
// binary PCD data by the declared size, silently zero-fills malformed ASCII
// lines, and aborts (assert) on some PLY layouts. These parse the header and
// check it against the file before PCL sees it; each throws IoError. The PCD
// check returns the offset just past the point data.
std::uint64_t checkPcdFile(const std::string& path);
void checkPlyFile(const std::string& path);

// Format-specific entry points (also used by tests).
PointCloud readPcd(const std::string& path);
// encoding: "ascii", "binary" or "binary_compressed". Colour is written as a
// PCL-style "rgba" U field (alpha 255); organized clouds keep width x height.
void savePcd(const PointCloud& cloud, const std::string& path,
             const std::string& encoding = "binary");
PointCloud readPly(const std::string& path);
// Vertex-only PLY: float x y z, uchar red green blue, float intensity.
void savePly(const PointCloud& cloud, const std::string& path, bool binary = true);

PointCloud readTextCloud(const std::string& path);
void writeTextCloud(const PointCloud& cloud, const std::string& path, char delimiter = ' ');
PointCloud readLas(const std::string& path);
// LAS 1.2 format 0 (format 2 when the cloud has colour); coordinates stored with
// the given scale and an offset at the cloud's minimum. Non-finite points are
// skipped (LAS cannot mark a missing point).
void writeLas(const PointCloud& cloud, const std::string& path, double scale = 0.0001);

}  // namespace orchard
