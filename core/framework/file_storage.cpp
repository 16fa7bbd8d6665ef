#include "framework/file_storage.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "framework/atomic_file.h"
#include "framework/errors.h"

namespace orchard {
namespace {

// OpenCV 4.6's YAML parser loops forever on some malformed files, e.g. a
// number with a trailing '-' alone on a line less indented than its map
// ("   cols: 3\n  1.0-\n", found by fuzzing), and nothing can stop it once it
// runs. Calibration files are "key: value" lines, "- item" lines and flow
// sequences ("data: [ ..." over several lines); any other line is refused
// before OpenCV sees the file, naming the line.
// A key as OpenCV writes them: a letter or '_', then letters, digits, '_',
// '-' or '.'.
bool isKey(const std::string& k) {
  if (k.empty() || !(std::isalpha(static_cast<unsigned char>(k[0])) || k[0] == '_')) return false;
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

void checkYamlShape(const std::string& path, const std::string& text) {
  // Calibrations are text: NUL and control bytes (fuzzed XML with NULs in its
  // declaration made OpenCV read through a null pointer) are refused for
  // both XML and YAML.
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
      throw IoError(path, "not a text file: control byte " + std::to_string(c) + " at offset " + std::to_string(i));
  }
  if (text.rfind("%YAML", 0) != 0) return;  // XML, or not YAML at all: OpenCV says so itself
  std::istringstream lines(text);
  int depth = 0;  // open [ and { of a flow collection
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (number == 1 || first == std::string::npos || line[first] == '#' || line == "---" || line == "...") continue;
    const std::string content = line.substr(first);
    const bool item = content == "-" || content.rfind("- ", 0) == 0;
    const std::string entry = item ? content.substr(std::min<std::size_t>(2, content.size())) : content;
    const std::size_t colon = entry.find(':');
    const bool pair = colon != std::string::npos && isKey(entry.substr(0, colon)) &&
                      (colon + 1 == entry.size() || entry[colon + 1] == ' ' || entry[colon + 1] == '\t');
    // The only tags OpenCV writes; others ("!rix", "!!ope") are fuzz-made.
    if (pair && depth == 0) {
      const std::size_t value = entry.find_first_not_of(" \t", colon + 1);
      if (value != std::string::npos && entry[value] == '!') {
        const std::string tag = entry.substr(value, entry.find_first_of(" \t", value) - value);
        if (tag != "!!opencv-matrix" && tag != "!!opencv-nd-matrix" && tag != "!!opencv-seq")
          throw IoError(path, "line " + std::to_string(number) + ": unknown tag '" + tag.substr(0, 30) +
                                  "' (OpenCV writes !!opencv-matrix)");
      }
    }
    if (depth == 0 && !item && !pair)
      throw IoError(path, "line " + std::to_string(number) + ": expected 'key: value', found '" +
                              content.substr(0, 40) + "' (refused before OpenCV's YAML parser, which can hang on it)");
    bool quoted = false;
    for (char c : content) {
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      if (c == '#') break;
      if (c == '[' || c == '{') ++depth;
      if ((c == ']' || c == '}') && depth > 0) --depth;
    }
  }
}

}  // namespace

void readFileStorage(const std::string& path, const std::string& what,
                     const std::function<void(const cv::FileStorage&)>& read) {
  try {
    checkYamlShape(path, readFile(path));
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw IoError(path, "cannot open as " + what);
    if (!fs.root().isMap()) throw IoError(path, "not " + what + ": the top level is no map of keys");
    read(fs);
  } catch (const Error&) {
    throw;
  } catch (const cv::Exception& e) {
    throw IoError(path, "not a readable " + what + " (" + e.err + ")");
  } catch (const std::exception& e) {
    throw IoError(path, "not a readable " + what + " (" + e.what() + ")");
  }
}

namespace {
int wholeNumber(const cv::FileNode& n, const std::string& name, int lo, int hi, const std::string& path) {
  if (n.empty() || (!n.isReal() && !n.isInt()))
    throw IoError(path, name + " must be a number");
  const double v = n.real();
  if (!std::isfinite(v) || v != std::floor(v) || v < lo || v > hi)
    throw IoError(path, name + " must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}
}  // namespace

cv::Mat fileStorageMat(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::FileNode n = fs[key];
  if (n.empty()) return {};
  if (!n.isMap()) throw IoError(path, key + " is not a matrix (rows, cols, dt, data)");
  const int rows = wholeNumber(n["rows"], key + ".rows", 1, 10000, path);
  const int cols = wholeNumber(n["cols"], key + ".cols", 1, 10000, path);
  const cv::FileNode dt = n["dt"], data = n["data"];
  if (!dt.isString()) throw IoError(path, key + ".dt must name the element type");
  if (!data.isSeq()) throw IoError(path, key + ".data must be a list of numbers");
  const std::string type = dt.string();
  // "d", "f", "3d" ...: a leading channel count, then the element type.
  std::size_t channels = 1;
  if (!type.empty() && type[0] >= '1' && type[0] <= '4') channels = static_cast<std::size_t>(type[0] - '0');
  const std::size_t expected = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * channels;
  if (data.size() != expected)
    throw IoError(path, key + " declares " + std::to_string(rows) + "x" + std::to_string(cols) + " but holds " +
                            std::to_string(data.size()) + " numbers");
  cv::Mat m;
  n >> m;
  if (m.rows != rows || m.cols != cols) throw IoError(path, key + " is not a readable matrix");
  return m;
}

int fileStorageInt(const cv::FileStorage& fs, const std::string& key, int lo, int hi, const std::string& path) {
  const cv::FileNode n = fs[key];
  if (n.empty()) throw IoError(path, "missing key \"" + key + "\"");
  return wholeNumber(n, "\"" + key + "\"", lo, hi, path);
}

}  // namespace orchard
