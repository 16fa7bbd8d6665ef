#include "framework/calibration_tree.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/input_limits.h"
#include "framework/xml_shape.h"

namespace orchard {

const CalibNode* CalibNode::find(const std::string& key) const {
  if (kind != Kind::Map) return nullptr;
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

namespace {

// [-+]? (digits [. digits?] | . digits) ([eE] [-+]? digits)? -- decimal only,
// so "0x10" or "1_000" are text, as everywhere in OrchardLab. By hand: a
// std::regex per matrix element made a 250,000-number file take seconds.
bool isDecimal(const std::string& s) {
  std::size_t i = 0, n = s.size();
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  if (i < n && (s[i] == '-' || s[i] == '+')) ++i;
  const std::size_t whole = digits();
  std::size_t fraction = 0;
  if (i < n && s[i] == '.') {
    ++i;
    fraction = digits();
  }
  if (whole == 0 && fraction == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '-' || s[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

}  // namespace

std::optional<double> CalibNode::number() const {
  if (kind != Kind::Scalar || quoted) return std::nullopt;
  if (isDecimal(scalar)) return std::strtod(scalar.c_str(), nullptr);
  // YAML's (and OpenCV's) spellings of infinity and NaN.
  std::string s = scalar;
  const bool minus = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.erase(0, 1);
  if (s == ".inf" || s == ".Inf" || s == ".INF") return minus ? -HUGE_VAL : HUGE_VAL;
  if (s == scalar && (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".Nan")) return std::nan("");
  return std::nullopt;
}

namespace {

constexpr int kMaxXmlDepth = 64;

std::string exactText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// cv::FileNode (XML) into the tree. Only sizes OpenCV has already read are
// walked; no matrix is allocated from what rows and cols declare.
CalibNode fromFileNode(const cv::FileNode& n, const std::string& path, int depth) {
  if (depth > kMaxXmlDepth) throw IoError(path, "nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  CalibNode node;
  if (n.isMap()) {
    node.kind = CalibNode::Kind::Map;
    for (const cv::FileNode& child : n) node.entries.emplace_back(child.name(), fromFileNode(child, path, depth + 1));
  } else if (n.isSeq()) {
    node.kind = CalibNode::Kind::Seq;
    for (const cv::FileNode& child : n) node.items.push_back(fromFileNode(child, path, depth + 1));
  } else if (n.isInt() || n.isReal()) {
    node.kind = CalibNode::Kind::Scalar;
    node.scalar = n.isInt() ? std::to_string(static_cast<int>(n)) : exactText(n.real());
  } else if (n.isString()) {
    node.kind = CalibNode::Kind::Scalar;
    node.scalar = n.string();
    node.quoted = true;
  }
  return node;
}

CalibNode readXml(const std::string& path, const std::string& text, const std::string& what) {
  // OpenCV's XML parser reads through a null pointer on some malformed
  // text (one ending inside a tag): only well-formed XML reaches it.
  requireXmlShape(text, path, kMaxXmlDepth);
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw IoError(path, "cannot open as " + what);
    return fromFileNode(fs.root(), path, 0);
  } catch (const Error&) {
    throw;
  } catch (const cv::Exception& e) {
    throw IoError(path, "not a readable " + what + " (" + e.err + ")");
  } catch (const std::exception& e) {
    throw IoError(path, "not a readable " + what + " (" + e.what() + ")");
  }
}

int wholeNumber(const CalibNode* n, const std::string& name, int lo, int hi, const std::string& path) {
  const std::optional<double> v = n ? n->number() : std::nullopt;
  if (!v) throw IoError(path, name + " must be a number");
  if (!std::isfinite(*v) || *v != std::floor(*v) || *v < lo || *v > hi)
    throw IoError(path, name + " must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(*v);
}

}  // namespace

CalibNode readCalibrationFile(const std::string& path, const std::string& what) {
  // A calibration is a few kB; 64 MB of text would hold a 2000 x 2000 matrix.
  // Checked before the file is read, so a huge file is never loaded.
  requireRegularFile(path);
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > (64u << 20)) throw IoError(path, "over 64 MB: not " + what);
  const std::string text = readFile(path);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
      throw IoError(path, "not a text file: control byte " + std::to_string(c) + " at offset " + std::to_string(i));
  }
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool xml = first != std::string::npos && text.compare(first, 1, "<") == 0;
  CalibNode root = xml ? readXml(path, text, what) : parseCalibrationYaml(path, text);
  if (root.kind != CalibNode::Kind::Map) throw IoError(path, "not " + what + ": the top level is no map of keys");
  return root;
}

cv::Mat calibMatrix(const CalibNode& root, const std::string& key, const std::string& path) {
  const CalibNode* n = root.find(key);
  if (!n) return {};
  if (n->kind != CalibNode::Kind::Map) throw IoError(path, key + " is not a matrix (rows, cols, dt, data)");
  const int rows = wholeNumber(n->find("rows"), key + ".rows", 1, 10000, path);
  const int cols = wholeNumber(n->find("cols"), key + ".cols", 1, 10000, path);
  const CalibNode* dt = n->find("dt");
  const CalibNode* data = n->find("data");
  // dt: an optional channel count 1-4, then OpenCV's element letter
  // (u c w s i f d h); ROS camera_info files have none (doubles).
  int channels = 1;
  char element = 'd';
  if (dt) {
    static const std::regex type("([1-4]?)([ucwsifdh])");
    std::smatch m;
    if (dt->kind != CalibNode::Kind::Scalar || !std::regex_match(dt->scalar, m, type))
      throw IoError(path, key + ".dt must name the element type (d, f, 3d, ...)");
    if (m[1].length() > 0) channels = std::stoi(m[1]);
    element = m[2].str()[0];
  }
  if (!data || data->kind != CalibNode::Kind::Seq) throw IoError(path, key + ".data must be a list of numbers");
  const std::size_t expected = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * channels;
  if (data->items.size() != expected)
    throw IoError(path, key + " declares " + std::to_string(rows) + "x" + std::to_string(cols) + " but holds " +
                            std::to_string(data->items.size()) + " numbers");
  cv::Mat m(rows, cols, CV_64FC(channels));
  double* out = m.ptr<double>();
  for (std::size_t i = 0; i < expected; ++i) {
    const std::optional<double> v = data->items[i].number();
    if (!v) throw IoError(path, key + ".data: item " + std::to_string(i + 1) + " is not a number");
    // As OpenCV reads a float matrix: each number rounded to float (guarded:
    // a cast of a double beyond float's range is undefined).
    out[i] = element != 'f' || !std::isfinite(*v) ? *v
             : std::abs(*v) > FLT_MAX             ? std::copysign(HUGE_VAL, *v)
                                                  : static_cast<double>(static_cast<float>(*v));
  }
  return m;
}

int calibInt(const CalibNode& root, const std::string& key, int lo, int hi, const std::string& path) {
  const CalibNode* n = root.find(key);
  if (!n) throw IoError(path, "missing key \"" + key + "\"");
  return wholeNumber(n, "\"" + key + "\"", lo, hi, path);
}

std::optional<double> calibNumber(const CalibNode& root, const std::string& key, const std::string& path) {
  const CalibNode* n = root.find(key);
  if (!n) return std::nullopt;
  const std::optional<double> v = n->number();
  if (!v) throw IoError(path, "\"" + key + "\" must be a number");
  return v;
}

std::optional<std::string> calibString(const CalibNode& root, const std::string& key) {
  const CalibNode* n = root.find(key);
  if (!n || n->kind != CalibNode::Kind::Scalar) return std::nullopt;
  return n->scalar;
}

}  // namespace orchard
