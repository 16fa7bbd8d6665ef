#pragma once
// Calibration files (OpenCV FileStorage YAML and XML, ROS camera_info YAML)
// read into one small tree, without trusting them.
//
// YAML is parsed here (calibration_yaml.cpp), not by cv::FileStorage: OpenCV
// 4.6's YAML parser loops forever on some malformed files (fuzzing found a new
// such file nearly every 30 s), allocates a matrix by its declared rows x cols
// before it looks at the data (a 200-byte file asked for 48 GB), and throws
// exceptions of its own. The subset read is what calibration writers produce:
// block maps and sequences by indentation, flow [ ] and { } over several
// lines, plain and quoted scalars, comments, a %YAML directive and "---";
// tags (!!opencv-matrix) are skipped, since a matrix is known by its keys.
// Anchors, aliases, block scalars (| >) and several documents are refused,
// naming the line. XML still goes through cv::FileStorage (its parser held up
// under fuzzing once NUL bytes were refused), but is copied into the same tree,
// so no matrix is ever allocated from a declared size.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace orchard {

struct CalibNode {
  enum class Kind { Null, Scalar, Seq, Map };
  Kind kind = Kind::Null;
  std::string scalar;  // Scalar: its text, unquoted
  bool quoted = false;  // written in quotes: a string, never a number
  std::vector<CalibNode> items;  // Seq
  std::vector<std::pair<std::string, CalibNode>> entries;  // Map, in file order
  int line = 0;  // 1-based line where the node starts (0 for XML)

  // The value under `key` of a Map, nullptr when absent or not a Map.
  const CalibNode* find(const std::string& key) const;
  // A decimal number (OpenCV's .Inf, -.Inf and .NaN too); nullopt for text,
  // quoted scalars, hexadecimal and anything that is not a Scalar.
  std::optional<double> number() const;
};

// Parses YAML text as described above. IoError(path, "line N: ...") on
// anything outside the subset; nesting deeper than 64 levels is refused.
CalibNode parseCalibrationYaml(const std::string& path, const std::string& text);

// Reads the file at `path` (`what` names it in errors, e.g. "OpenCV
// calibration file"): XML when it starts with "<?xml" or "<opencv_storage",
// YAML otherwise. Control bytes are refused (fuzzed XML with NULs made OpenCV
// read through a null pointer), as is a top level that is no map.
CalibNode readCalibrationFile(const std::string& path, const std::string& what);

// The matrix under `key` as CV_64F with its channels: an "!!opencv-matrix"
// (rows, cols, dt, data) or a ROS camera_info matrix (rows, cols, data: dt
// absent means double). Empty when the key is absent. IoError unless rows and
// cols are whole numbers in 1..10000, dt names an OpenCV element type, and the
// data hold exactly rows x cols x channels numbers.
cv::Mat calibMatrix(const CalibNode& root, const std::string& key, const std::string& path);

// A whole number in [lo, hi] under `key`; IoError when missing or not one.
int calibInt(const CalibNode& root, const std::string& key, int lo, int hi, const std::string& path);

// The number under `key`, nullopt when absent; IoError when present but not a
// number.
std::optional<double> calibNumber(const CalibNode& root, const std::string& key, const std::string& path);

// The scalar text under `key` (quoted or not), nullopt when absent or not a
// scalar.
std::optional<std::string> calibString(const CalibNode& root, const std::string& key);

}  // namespace orchard
