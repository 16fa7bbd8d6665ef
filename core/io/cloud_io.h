#pragma once
// Reading and writing point clouds. The format is chosen by the file extension
// (case-insensitive):
//   .pcd            PCL, ascii / binary / binary_compressed (via PCL)
//   .ply            ascii / binary (via PCL)
//   .xyz .txt .csv  text: delimiter (space, tab, comma, semicolon) and an optional
//                   header line are detected; columns x y z [r g b] [intensity],
//                   or named by the header (x,y,z,r,g,b,red,green,blue,intensity,i)
//   .las            LAS 1.2-1.4, point formats 0-3 and 6-8, scale and offset applied
//   .laz            refused: compressed LAS; the message says how to convert it
// Organized PCD clouds keep width and height. Every failure throws IoError with
// the file name and the problem; nothing here crashes on bad input.
#include <string>

#include "framework/cloud.h"

namespace orchard {

PointCloud loadCloud(const std::string& path);
// Writes by extension (.pcd binary, .ply binary, .xyz/.txt/.csv, .las); atomic.
void saveCloud(const PointCloud& cloud, const std::string& path);

// Format-specific entry points (also used by tests).
PointCloud readTextCloud(const std::string& path);
void writeTextCloud(const PointCloud& cloud, const std::string& path, char delimiter = ' ');
PointCloud readLas(const std::string& path);
// LAS 1.2 format 0 (format 2 when the cloud has colour); coordinates stored with
// the given scale and an offset at the cloud's minimum.
void writeLas(const PointCloud& cloud, const std::string& path, double scale = 0.0001);

}  // namespace orchard
