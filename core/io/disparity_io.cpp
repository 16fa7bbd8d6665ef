#include "io/disparity_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"

namespace orchard {

namespace {

constexpr float kNone = std::numeric_limits<float>::quiet_NaN();

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

bool isSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

bool looksLikePfm(const std::string& bytes) {
  return bytes.size() >= 3 && bytes[0] == 'P' && (bytes[1] == 'f' || bytes[1] == 'F') && isSpace(bytes[2]);
}

// Reads the header's whitespace-separated tokens; writers differ on whether
// width and height share a line, so only the token order is relied on.
class HeaderReader {
 public:
  HeaderReader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  std::string token(const char* what) {
    while (pos_ < bytes_.size() && isSpace(bytes_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !isSpace(bytes_[pos_]) && pos_ - start < 32) ++pos_;
    if (pos_ == start) throw IoError(path_, std::string("PFM header ends before the ") + what);
    return bytes_.substr(start, pos_ - start);
  }
  long long integer(const char* what) {
    const std::string t = token(what);
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (*end != '\0') throw IoError(path_, std::string("PFM header: the ") + what + " '" + t + "' is not a number");
    return v;
  }
  double real(const char* what) {
    const std::string t = token(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (*end != '\0') throw IoError(path_, std::string("PFM header: the ") + what + " '" + t + "' is not a number");
    return v;
  }
  // Exactly one whitespace byte separates the scale from the binary data;
  // skipping more would eat pixel bytes that happen to look like spaces.
  std::size_t dataStart() {
    if (pos_ >= bytes_.size() || !isSpace(bytes_[pos_]))
      throw IoError(path_, "PFM header: no line break after the scale");
    return pos_ + 1;
  }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

cv::Mat parsePfm(const std::string& bytes, const std::string& path) {
  if (!looksLikePfm(bytes)) throw IoError(path, "not a PFM file (it does not start with 'Pf' or 'PF')");
  HeaderReader header(bytes, path);
  const int channels = header.token("magic") == "PF" ? 3 : 1;
  const long long width = header.integer("width"), height = header.integer("height");
  constexpr long long kMaxSide = 1 << 20;
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    throw IoError(path, "PFM header: implausible size " + std::to_string(width) + "x" + std::to_string(height));
  const double scale = header.real("scale");
  if (!std::isfinite(scale) || scale == 0)
    throw IoError(path, "PFM header: the scale must be a non-zero number (its sign gives the byte order)");
  const std::size_t start = header.dataStart();
  const std::uint64_t needed = static_cast<std::uint64_t>(width) * height * channels * 4;
  const std::uint64_t present = bytes.size() - start;
  // Trailing bytes are tolerated (some writers end with a newline); missing ones are not.
  if (present < needed)
    throw IoError(path, "truncated PFM: a " + std::to_string(width) + "x" + std::to_string(height) + " image needs " +
                            std::to_string(needed) + " bytes of pixel data, the file holds " + std::to_string(present));

  const bool swap = (scale < 0) != hostIsLittleEndian();
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  cv::Mat out(h, w, CV_32FC(channels));
  const std::size_t rowBytes = static_cast<std::size_t>(w) * channels * 4;
  for (int r = 0; r < h; ++r) {
    // The file's first row is the image's bottom one.
    unsigned char* dst = out.ptr<unsigned char>(h - 1 - r);
    std::memcpy(dst, bytes.data() + start + r * rowBytes, rowBytes);
    if (swap)
      for (std::size_t i = 0; i < rowBytes; i += 4) {
        std::swap(dst[i], dst[i + 3]);
        std::swap(dst[i + 1], dst[i + 2]);
      }
  }
  cv::Mat flat = out.reshape(1);
  for (int r = 0; r < flat.rows; ++r) {
    float* p = flat.ptr<float>(r);
    for (int c = 0; c < flat.cols; ++c)
      if (std::isinf(p[c])) p[c] = kNone;  // Middlebury writes infinity for "unknown"
  }
  if (channels == 3) cv::cvtColor(out, out, cv::COLOR_RGB2BGR);  // PFM is RGB, OpenCV BGR
  return out;
}

// One channel from a decoded image. A grey map saved as RGB (all colour
// channels equal) is accepted; a real colour image is not a disparity map.
cv::Mat singleChannel(const cv::Mat& image, const std::string& path) {
  if (image.channels() == 1) return image;
  std::vector<cv::Mat> ch;
  cv::split(image, ch);
  const int colours = std::min(image.channels(), 3);  // an alpha channel says nothing
  for (int i = 1; i < colours; ++i)
    if (cv::norm(ch[0], ch[i], cv::NORM_INF) != 0)
      throw IoError(path, "is a colour image, not a disparity map");
  return ch[0];
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string encodePfm(const cv::Mat& d) {
  const bool little = hostIsLittleEndian();
  std::string out = "Pf\n" + std::to_string(d.cols) + " " + std::to_string(d.rows) + "\n" + (little ? "-1" : "1") +
                    "\n";  // the scale's sign states the byte order: ours, so no swapping
  const std::size_t headerSize = out.size(), rowBytes = static_cast<std::size_t>(d.cols) * 4;
  out.resize(headerSize + rowBytes * d.rows);
  std::vector<float> row(d.cols);
  for (int r = 0; r < d.rows; ++r) {
    const float* src = d.ptr<float>(d.rows - 1 - r);  // bottom row first
    for (int c = 0; c < d.cols; ++c)
      row[c] = std::isnan(src[c]) ? std::numeric_limits<float>::infinity() : src[c];
    std::memcpy(&out[headerSize + r * rowBytes], row.data(), rowBytes);
  }
  return out;
}

// KITTI's 16-bit PNG: round(d * 256), 0 = none. A disparity that rounds to 0
// (or is negative, or NaN) cannot be told from "none" and is written as none.
std::string encodeKittiPng(const cv::Mat& d, const std::string& path) {
  constexpr double kMax = 65535.0 / 256.0;
  cv::Mat m(d.size(), CV_16U);
  for (int r = 0; r < d.rows; ++r) {
    const float* src = d.ptr<float>(r);
    std::uint16_t* dst = m.ptr<std::uint16_t>(r);
    for (int c = 0; c < d.cols; ++c) {
      const float v = src[c];
      if (!std::isfinite(v) || v <= 0) {
        dst[c] = 0;
        continue;
      }
      // Clamping would silently corrupt large disparities (full-size Middlebury).
      if (v > kMax)
        throw IoError(path, "disparity " + std::to_string(v) + " exceeds the 16-bit PNG range (at most " +
                                std::to_string(kMax) + " px); write a .pfm instead");
      dst[c] = static_cast<std::uint16_t>(std::lround(v * 256.0));
    }
  }
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", m, buffer)) throw IoError(path, "cannot encode the 16-bit PNG");
  return std::string(buffer.begin(), buffer.end());
}

}  // namespace

cv::Mat readPfm(const std::string& path) { return parsePfm(readFile(path), path); }

cv::Mat readDisparity(const std::string& path, double scale8) {
  if (!(scale8 > 0) || !std::isfinite(scale8))
    throw Error("readDisparity: the 8-bit scale must be a positive number (" + path + ")");
  const std::string bytes = readFile(path);
  // The content decides, not the extension: a PFM is recognised by its magic.
  if (looksLikePfm(bytes)) {
    cv::Mat d = parsePfm(bytes, path);
    if (d.channels() != 1) throw IoError(path, "is a colour PFM (PF), not a disparity map (Pf)");
    return d;
  }
  const std::vector<uchar> buffer(bytes.begin(), bytes.end());
  const cv::Mat image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw IoError(path, "not a disparity map OpenCV can decode (PFM, PNG or TIFF expected)");
  const cv::Mat raw = singleChannel(image, path);
  cv::Mat d;
  switch (raw.depth()) {
    case CV_8U: raw.convertTo(d, CV_32F, 1.0 / scale8); break;
    case CV_16U: raw.convertTo(d, CV_32F, 1.0 / 256.0); break;
    case CV_32F: d = raw.clone(); break;
    default: throw IoError(path, "unsupported pixel type for a disparity map (8-bit, 16-bit or float expected)");
  }
  // Every one of these formats writes 0 where it has no disparity.
  for (int r = 0; r < d.rows; ++r) {
    float* p = d.ptr<float>(r);
    for (int c = 0; c < d.cols; ++c)
      if (p[c] == 0 || !std::isfinite(p[c])) p[c] = kNone;
  }
  return d;
}

void writeDisparity(const cv::Mat& disparity, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".pfm" && ext != ".png")
    throw IoError(path, (ext.empty() ? std::string("no file extension") : "unsupported extension '" + ext + "'") +
                            ": disparity maps are written as .pfm (float) or .png (16-bit, KITTI)");
  if (disparity.empty()) throw IoError(path, "the disparity map to write is empty");
  if (disparity.channels() != 1) throw IoError(path, "a disparity map to write must have one channel");
  cv::Mat d;
  disparity.convertTo(d, CV_32F);
  writeFileAtomically(path, ext == ".pfm" ? encodePfm(d) : encodeKittiPng(d, path));
}

}  // namespace orchard
