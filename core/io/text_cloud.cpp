// Text point clouds (.xyz .txt .csv): one point per line. The whole file is
// read into memory and scanned with std::from_chars over string_views, because
// iostream extraction per token is ~10x slower and these files reach millions
// of lines.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"

namespace orchard {
namespace {

enum Column { kX, kY, kZ, kR, kG, kB, kI, kIgnored };
constexpr char kWhitespace = ' ';  // delimiter value meaning "runs of spaces/tabs"

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (isBlank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool isComment(std::string_view line) {
  return (!line.empty() && line[0] == '#') || (line.size() >= 2 && line[0] == '/' && line[1] == '/');
}

// Splits into `out` (reused between lines so parsing allocates nothing). A
// trailing delimiter ("1,2,3,") does not create an empty last column.
void split(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  if (delim == kWhitespace) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && isBlank(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !isBlank(line[i])) ++i;
      if (i > start) out.push_back(line.substr(start, i - start));
    }
    return;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t d = line.find(delim, start);
    out.push_back(trim(line.substr(start, d == std::string_view::npos ? std::string_view::npos : d - start)));
    if (d == std::string_view::npos) break;
    start = d + 1;
  }
  if (out.size() > 1 && out.back().empty()) out.pop_back();
}

bool parseNumber(std::string_view tok, double& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);  // from_chars rejects '+'
  if (tok.empty()) return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (r.ptr != tok.data() + tok.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves v unset: a negative exponent underflowed to 0, else it overflowed.
    const bool tiny = tok.find("e-") != std::string_view::npos || tok.find("E-") != std::string_view::npos;
    v = (tiny ? 0.0 : std::numeric_limits<double>::infinity()) * (tok.front() == '-' ? -1.0 : 1.0);
    return true;
  }
  return r.ec == std::errc();
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (out.size() >= 2 && (out.front() == '"' || out.front() == '\'') && out.back() == out.front())
    out = out.substr(1, out.size() - 2);
  return out;
}

Column columnNamed(const std::string& n) {
  if (n == "x") return kX;
  if (n == "y") return kY;
  if (n == "z") return kZ;
  if (n == "r" || n == "red") return kR;
  if (n == "g" || n == "green") return kG;
  if (n == "b" || n == "blue") return kB;
  if (n == "intensity" || n == "i" || n == "scalar_intensity") return kI;
  return kIgnored;
}

bool allNumeric(const std::vector<std::string_view>& toks) {
  double v;
  for (auto t : toks)
    if (!parseNumber(t, v)) return false;
  return true;
}

// Maps header names to columns; empty result when the names do not describe a
// point cloud (no x, y and z), with the reason in `why`.
std::vector<Column> columnsFromHeader(const std::vector<std::string_view>& toks, std::string& why) {
  std::vector<Column> cols;
  std::array<int, kIgnored> seen{};
  for (auto t : toks) {
    const Column c = columnNamed(lower(t));
    if (c != kIgnored && seen[c]++) {
      why = "column '" + std::string(t) + "' appears twice";
      return {};
    }
    cols.push_back(c);
  }
  if (!seen[kX] || !seen[kY] || !seen[kZ]) {
    why = "no x, y and z columns";
    return {};
  }
  if ((seen[kR] + seen[kG] + seen[kB]) % 3 != 0) {
    why = "colour needs all three of r, g and b columns";
    return {};
  }
  return cols;
}

std::vector<Column> columnsByCount(std::size_t n) {
  switch (n) {
    case 3: return {kX, kY, kZ};
    case 4: return {kX, kY, kZ, kI};
    case 6: return {kX, kY, kZ, kR, kG, kB};
    case 7: return {kX, kY, kZ, kR, kG, kB, kI};
    default: return {};
  }
}

std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 60;  // keep the one-line message readable
  std::string out(s.substr(0, kMax));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "'" + out + (s.size() > kMax ? "...'" : "'");
}

}  // namespace

PointCloud readTextCloud(const std::string& path) {
  const std::string data = readFile(path);
  std::string_view all(data);
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);  // UTF-8 BOM from spreadsheet exports

  char delim = 0;
  std::vector<Column> cols;
  std::vector<std::string_view> toks;
  std::string_view lastComment;
  PointCloud cloud;
  std::vector<float> colour;  // r g b per point, scaled once the range is known
  float maxColour = 0.0f;
  bool hasColour = false, hasIntensity = false;

  std::size_t lineNo = 0, pos = 0;
  while (pos < all.size()) {
    const std::size_t nl = all.find('\n', pos);
    const std::string_view line =
        trim(all.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    pos = nl == std::string_view::npos ? all.size() : nl + 1;
    ++lineNo;
    if (line.empty()) continue;
    if (isComment(line)) {
      if (cols.empty()) lastComment = line;
      continue;
    }
    // Built only for a message: a string per line would cost an allocation each.
    const auto where = [&] { return "line " + std::to_string(lineNo) + ": "; };

    if (cols.empty()) {
      // The first content line fixes the delimiter and the column layout.
      delim = line.find(';') != std::string_view::npos   ? ';'
              : line.find(',') != std::string_view::npos ? ','
                                                         : kWhitespace;
      split(line, delim, toks);
      std::string why;
      if (!allNumeric(toks)) {
        cols = columnsFromHeader(toks, why);
        if (cols.empty())
          throw IoError(path, where() + "neither numbers nor a header naming x, y and z columns (" +
                                  why + "): " + quoted(line));
        hasColour = std::find(cols.begin(), cols.end(), kR) != cols.end();
        hasIntensity = std::find(cols.begin(), cols.end(), kI) != cols.end();
        continue;
      }
      // A numeric first line may follow a commented header such as
      // "//X,Y,Z,R,G,B" (CloudCompare) or "# x y z" (writeTextCloud).
      if (!lastComment.empty()) {
        std::string_view c = lastComment.substr(lastComment[0] == '#' ? 1 : 2);
        std::vector<std::string_view> names;
        split(trim(c), delim, names);
        if (names.size() == toks.size() && !allNumeric(names)) cols = columnsFromHeader(names, why);
      }
      if (cols.empty()) cols = columnsByCount(toks.size());
      if (cols.empty())
        throw IoError(path, where() + std::to_string(toks.size()) +
                                " columns and no header line; expected 3 (x y z), 4 (x y z "
                                "intensity), 6 (x y z r g b) or 7 (x y z r g b intensity), or a "
                                "header line naming the columns");
      hasColour = std::find(cols.begin(), cols.end(), kR) != cols.end();
      hasIntensity = std::find(cols.begin(), cols.end(), kI) != cols.end();
    } else {
      split(line, delim, toks);
    }

    if (toks.size() != cols.size())
      throw IoError(path, where() + "expected " + std::to_string(cols.size()) + " numbers, found " +
                              std::to_string(toks.size()));
    float v[kIgnored] = {};
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c] == kIgnored) continue;
      double d;
      if (!parseNumber(toks[c], d))
        throw IoError(path, where() + "column " + std::to_string(c + 1) + " is not a number: " +
                                quoted(toks[c]));
      v[cols[c]] = static_cast<float>(d);
    }
    cloud.points.emplace_back(v[kX], v[kY], v[kZ]);
    // "nan" marks a missing point; inf or an overflowing value is no position either.
    if (!cloud.points.back().allFinite()) cloud.points.back().setConstant(std::numeric_limits<float>::quiet_NaN());
    if (hasIntensity) cloud.intensity.push_back(v[kI]);
    if (hasColour) {
      for (int c = kR; c <= kB; ++c) {
        // Outside 0-255 it is neither 8-bit nor 0-1 colour: probably a column
        // (e.g. normals) that a header line should name.
        if (!(v[c] >= 0.0f && v[c] <= 255.0f))
          throw IoError(path, where() + "colour value " + std::to_string(v[c]) +
                                  " outside 0-255 (add a header line naming the columns if these "
                                  "are not colours)");
        maxColour = std::max(maxColour, v[c]);
        colour.push_back(v[c]);
      }
    }
  }
  if (cloud.points.empty()) throw IoError(path, "contains no points");

  if (hasColour) {
    // All values within 0-1 means float colour; otherwise 8-bit.
    const float scale = maxColour <= 1.0f ? 255.0f : 1.0f;
    cloud.rgb.resize(cloud.points.size());
    for (std::size_t i = 0; i < cloud.rgb.size(); ++i) {
      std::uint32_t packed = 0;
      for (int c = 0; c < 3; ++c) {
        const long b = std::lround(colour[3 * i + c] * scale);
        packed = (packed << 8) | static_cast<std::uint32_t>(std::clamp(b, 0L, 255L));
      }
      cloud.rgb[i] = packed;
    }
  }
  cloud.setUnorganized();
  cloud.source = path;
  return cloud;
}

void writeTextCloud(const PointCloud& cloud, const std::string& path, char delimiter) {
  checkWritable(cloud, path);
  if (delimiter != ' ' && delimiter != ',' && delimiter != ';' && delimiter != '\t')
    throw IoError(path, std::string("unsupported text delimiter '") + delimiter +
                            "' (use space, tab, comma or semicolon)");
  const char d = delimiter;
  std::string out;
  out.reserve(cloud.size() * (cloud.hasColor() ? 48 : 36) + 128);
  out += "# OrchardLab point cloud, " + std::to_string(cloud.size()) + " points\n# x";
  out += std::string(1, d) + "y" + d + "z";
  if (cloud.hasColor()) out += std::string(1, d) + "r" + d + "g" + d + "b";
  if (cloud.hasIntensity()) out += std::string(1, d) + "intensity";
  out += '\n';

  char buf[32];
  // Shortest representation that reads back to the same float.
  auto putFloat = [&](float f) {
    if (std::isnan(f)) {
      out += "nan";
      return;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    out.append(buf, r.ptr);
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    putFloat(p.x());
    out += d;
    putFloat(p.y());
    out += d;
    putFloat(p.z());
    if (cloud.hasColor()) {
      const std::uint32_t c = cloud.rgb[i];
      for (int shift = 16; shift >= 0; shift -= 8) {
        out += d;
        const auto r = std::to_chars(buf, buf + sizeof buf, (c >> shift) & 0xFF);
        out.append(buf, r.ptr);
      }
    }
    if (cloud.hasIntensity()) {
      out += d;
      putFloat(cloud.intensity[i]);
    }
    out += '\n';
  }
  writeFileAtomically(path, out);
}

}  // namespace orchard
