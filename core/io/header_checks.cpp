// The pre-flight header checks for the formats PCL decodes (PCD, PLY; see
// cloud_io.h): plain text parsing, free of PCL, run before PCL sees a file
// because PCL trusts headers (maps binary data by the declared size, reads
// lines after DATA as more header, zero-fills malformed ASCII lines, asserts
// on some PLY layouts).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "framework/input_limits.h"
#include "io/cloud_io.h"

namespace orchard {
namespace {
std::vector<std::string> tokens(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  for (std::string t; ss >> t;) out.push_back(t);
  return out;
}

bool parseU64(const std::string& s, std::uint64_t& v) {
  if (s.empty() || s.size() > 19 ||
      !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  v = std::stoull(s);
  return true;
}

std::uint64_t fileSizeOf(std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const auto end = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  return end;
}

std::string truncated(std::uint64_t expected, std::uint64_t found, const char* what) {
  return "truncated: expected " + std::to_string(expected) + " " + what + ", found " +
         std::to_string(found);
}

// Reads header lines up to and including `lastKeyword`; the stream is then at
// the first byte of the body. The cap keeps a binary non-header file from
// being scanned to the end as one giant "line".
std::vector<std::string> headerLines(std::ifstream& in, const std::string& path,
                                     const std::string& lastKeyword, const char* format) {
  constexpr std::size_t kMaxHeader = 1 << 20;
  std::vector<std::string> lines;
  std::size_t total = 0;
  for (std::string line; total <= kMaxHeader && std::getline(in, line);) {
    total += line.size() + 1;
    lines.push_back(line);
    const auto t = tokens(line);
    if (!t.empty() && t[0] == lastKeyword) return lines;
  }
  throw IoError(path, std::string("not a ") + format + " file, or its header is truncated: no '" +
                          lastKeyword + "' line");
}

// Walks the non-blank lines of an ASCII body. With `valuesPerLine` > 0 each of
// the first `needed` lines must hold that many numbers (PCL would silently
// turn a short line into a point at the origin). Returns the lines found.
std::uint64_t checkAsciiBody(std::ifstream& in, const std::string& path, std::uint64_t needed,
                             std::size_t valuesPerLine, std::size_t firstLineNo) {
  std::uint64_t found = 0;
  std::size_t lineNo = firstLineNo;
  for (std::string line; found < needed && std::getline(in, line); ++lineNo) {
    // PCL skips only empty lines; a whitespace-only one would become a point.
    if (line.empty() || (valuesPerLine == 0 && line.find_first_not_of(" \t\r") == std::string::npos))
      continue;
    ++found;
    if (valuesPerLine == 0) continue;
    std::istringstream ss(line);
    std::size_t n = 0;
    for (std::string t; ss >> t; ++n) {
      double v;
      const char* b = t.data() + (t[0] == '+');
      const auto r = std::from_chars(b, t.data() + t.size(), v);
      if ((r.ec != std::errc() && r.ec != std::errc::result_out_of_range) || r.ptr != t.data() + t.size())
        throw IoError(path, "line " + std::to_string(lineNo) + ": '" + t.substr(0, 40) + "' is not a number");
    }
    if (n != valuesPerLine)
      throw IoError(path, "line " + std::to_string(lineNo) + ": expected " + std::to_string(valuesPerLine) +
                              " numbers, found " + std::to_string(n));
  }
  return found;
}

// True when a non-blank line follows: the header declared fewer points than
// the body holds (a WIDTH of half the real count), which PCL would read
// without a word, dropping the rest.
bool moreLinesFollow(std::ifstream& in) {
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
  return false;
}

// PCL's header loop does not stop at DATA: it goes on reading lines while
// they are empty, comments or start with a header keyword, and parses those
// too. Binary data whose first bytes read as "COLUMNS ..." (or "WIDTH",
// "SIZE", ...) so redefines the fields after the size checks, and PCL then
// reads past its buffer. Such a file is refused.
void checkBinaryDoesNotReadAsHeader(std::ifstream& in, const std::string& path, std::uint64_t body,
                                    std::uint64_t remain) {
  static const char* kKeywords[] = {"VERSION", "FIELDS", "COLUMNS", "SIZE",   "TYPE",
                                    "COUNT",   "WIDTH",  "HEIGHT",  "VIEWPOINT", "POINTS", "DATA"};
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(remain, 1 << 16)), '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(body));
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size()))) return;  // the size checks report it
  std::istringstream lines(head);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (!first.empty() && first[0] == '#') continue;
    for (const char* k : kKeywords)
      if (first.rfind(k, 0) == 0)
        throw IoError(path, "corrupt: the binary point data begins with '" + std::string(k) +
                                "', which PCL would read as one more header line");
    return;
  }
}

bool zeroPadding(std::ifstream& in, std::uint64_t from, std::uint64_t bytes) {
  if (bytes > 65536) return false;
  std::string tail(bytes, '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(from));
  if (!in.read(tail.data(), static_cast<std::streamsize>(bytes))) return false;
  return tail.find_first_not_of('\0') == std::string::npos;
}

std::string moreDataThanDeclared(std::uint64_t declared, const char* what) {
  return "the data holds more than the " + std::to_string(declared) + " " + what +
         " the header declares (a wrong WIDTH/POINTS or element count?); refused rather than read in part";
}

std::uint64_t plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyElement {
  std::string name;
  std::uint64_t count = 0, record = 0;
  bool fixed = true;  // no list properties, so the byte size is known
  std::vector<std::pair<std::string, std::string>> props;  // type, name
};

// A value no scanner writes: NaN/inf, beyond 10^12 m, or a denormal-small
// non-zero. Numbers read in the wrong byte order are almost all of this kind.
template <typename T>
bool implausible(T v) {
  return !std::isfinite(v) || std::abs(v) > 1e12 || (v != 0 && std::abs(v) < 1e-20);
}

template <typename T>
T decodeAs(const unsigned char* p, bool bigEndian) {
  unsigned char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[bigEndian ? sizeof(T) - 1 - i : i];
  T v;
  std::memcpy(&v, b, sizeof v);
  return v;
}

// Mislabelled byte order is evident from float coordinates: read in the
// declared order most are implausible, read in the other order almost none
// are. Only then is the file refused; integer coordinates give no such sign.
void checkPlyByteOrder(std::ifstream& in, const std::string& path, const std::string& format,
                       const PlyElement& vertex) {
  if (format == "ascii") return;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> coords;  // offset, size
  std::uint64_t offset = 0;
  for (const auto& [type, name] : vertex.props) {
    const std::uint64_t size = plyTypeSize(type);
    const bool real = type == "float" || type == "float32" || type == "double" || type == "float64";
    if (real && (name == "x" || name == "y" || name == "z")) coords.emplace_back(offset, size);
    offset += size;
  }
  if (coords.size() != 3) return;
  const bool big = format == "binary_big_endian";
  const std::uint64_t n = std::min<std::uint64_t>(vertex.count, 256);
  std::vector<unsigned char> rec(vertex.record);
  std::uint64_t bad = 0, badSwapped = 0, values = 0;
  for (std::uint64_t i = 0; i < n && in.read(reinterpret_cast<char*>(rec.data()), static_cast<std::streamsize>(rec.size())); ++i)
    for (const auto& [at, size] : coords) {
      ++values;
      if (size == 4) {
        bad += implausible(decodeAs<float>(&rec[at], big));
        badSwapped += implausible(decodeAs<float>(&rec[at], !big));
      } else {
        bad += implausible(decodeAs<double>(&rec[at], big));
        badSwapped += implausible(decodeAs<double>(&rec[at], !big));
      }
    }
  if (values > 0 && bad * 2 >= values && badSwapped * 20 < values)
    throw IoError(path, std::string("the vertex coordinates read as ") + (big ? "little" : "big") +
                            "-endian numbers, but the header says " + format +
                            " (a mislabelled file?); refused rather than read as garbage");
}

}  // namespace

std::uint64_t checkPcdFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open file");
  const std::uint64_t fileSize = fileSizeOf(in);
  if (fileSize == 0) throw IoError(path, "empty file (0 bytes): contains no points");
  const auto lines = headerLines(in, path, "DATA", "PCD");
  const auto body = static_cast<std::uint64_t>(in.tellg());

  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  std::string encoding;
  // PCL needs these lines, and FIELDS, SIZE, TYPE, COUNT in this order.
  const std::vector<std::string> order = {"FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "POINTS", "DATA"};
  std::vector<int> seenAt(order.size(), -1);
  std::size_t blankLine = 0;  // the first, 1-based; 0: none
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const std::string& line = lines[ln];
    auto t = tokens(line);
    // PCL writes no blank header line, and its reader dereferenced null on
    // one holding only spaces before the header (a fuzz find): refused after
    // the lines' own errors, which say more.
    if (t.empty()) {
      if (blankLine == 0) blankLine = ln + 1;
      continue;
    }
    if (t[0][0] == '#') continue;
    const std::string key = t[0] == "COLUMNS" ? "FIELDS" : t[0];
    t.erase(t.begin());
    const auto bad = [&] { return IoError(path, "invalid PCD header line: '" + line.substr(0, 60) + "'"); };
    auto numbers = [&](std::vector<std::uint64_t>& out) {
      out.assign(t.size(), 0);
      for (std::size_t i = 0; i < t.size(); ++i)
        if (!parseU64(t[i], out[i])) throw bad();
    };
    auto single = [&](std::uint64_t& v) {
      if (t.size() != 1 || !parseU64(t[0], v)) throw bad();
    };
    const auto k = std::find(order.begin(), order.end(), key) - order.begin();
    // A keyword given twice: PCL reads each line as it comes, and an empty
    // first FIELDS line followed by a full one made it dereference null.
    if (k < static_cast<long>(order.size()) && seenAt[k] >= 0)
      throw IoError(path, "PCD header repeats its " + key + " line: '" + line.substr(0, 60) + "'");
    if (k < static_cast<long>(order.size())) seenAt[k] = static_cast<int>(ln);
    if ((key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT") && t.empty())
      throw IoError(path, "PCD header line " + key + " lists nothing");
    if (key == "FIELDS") fields = t;
    else if (key == "SIZE") numbers(sizes);
    else if (key == "TYPE") types = t;
    else if (key == "COUNT") numbers(counts);
    else if (key == "WIDTH") single(width);
    else if (key == "HEIGHT") single(height);
    else if (key == "POINTS") single(points);
    else if (key == "DATA") encoding = t.empty() ? "" : t[0];
    else if (key == "VIEWPOINT" && t.size() != 7) throw bad();
    else if (key != "VERSION" && key != "VIEWPOINT")
      throw IoError(path, "not a PCD file: unexpected header line '" + line.substr(0, 60) + "'");
  }
  if (blankLine) throw IoError(path, "PCD header has a blank line (line " + std::to_string(blankLine) + ")");
  for (std::size_t k = 0; k < order.size(); ++k)
    if (seenAt[k] < 0 && order[k] != "COUNT")
      throw IoError(path, "not a PCD file, or an incomplete header: no " + order[k] + " line");
  if (!(seenAt[0] < seenAt[1] && seenAt[1] < seenAt[2] && (seenAt[3] < 0 || seenAt[2] < seenAt[3])))
    throw IoError(path, "PCD header lists FIELDS, SIZE, TYPE and COUNT out of order");
  if (fields.empty()) throw IoError(path, "not a PCD file: the header has no FIELDS line");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    throw IoError(path, "PCD header is inconsistent: FIELDS, SIZE, TYPE and COUNT list different "
                        "numbers of entries");
  std::uint64_t record = 0, values = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const char ty = types[f].size() == 1 ? types[f][0] : '?';
    const std::uint64_t sz = sizes[f];
    if (!((ty == 'I' || ty == 'U' || ty == 'F') && (sz == 1 || sz == 2 || sz == 4 || sz == 8) &&
          (ty != 'F' || sz >= 4) && counts[f] >= 1 && counts[f] < (1u << 20)))
      throw IoError(path, "PCD field '" + fields[f] + "' has an unsupported type " + types[f] + ", size " +
                              std::to_string(sz) + " or count " + std::to_string(counts[f]));
    record += sz * counts[f];
    values += counts[f];
  }
  for (const char* need : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), need) != fields.end()) continue;
    std::string list;
    for (const auto& f : fields) list += (list.empty() ? "" : " ") + f;
    throw IoError(path, std::string("PCD file has no '") + need + "' field (fields: " + list + ")");
  }
  if (width > 0xFFFFFFFFull || height > 0xFFFFFFFFull || (height != 0 && width > ~0ull / height))
    throw IoError(path, "PCD WIDTH/HEIGHT out of range");
  if (points == 0 || width == 0 || height == 0) throw IoError(path, "contains no points");
  if (points != width * height)
    throw IoError(path, "PCD header is inconsistent: POINTS " + std::to_string(points) +
                            " differs from WIDTH x HEIGHT = " + std::to_string(width * height));
  // PCL sizes its buffer with 32-bit arithmetic.
  const std::uint64_t expected = points * record;
  if (points > 0x7FFFFFFFull || expected >= (1ull << 32))
    throw IoError(path, "too large for PCL's PCD reader (" + std::to_string(points) + " points)");

  // After the checks against the file's bytes (whose messages say more):
  // PCL holds the raw records and our decoded cloud (~20 bytes a point) at once.
  const auto withinBudget = [&](std::uint64_t end) {
    checkReaderAllocation(path, expected + points * 20, std::to_string(points) + " points");
    return end;
  };
  const std::uint64_t remain = fileSize - std::min(fileSize, body);
  if (encoding == "ascii") {
    const std::uint64_t found = checkAsciiBody(in, path, points, values, lines.size() + 1);
    if (found < points) throw IoError(path, truncated(points, found, "lines of point data"));
    if (moreLinesFollow(in)) throw IoError(path, moreDataThanDeclared(points, "points"));
    return withinBudget(fileSize);
  }
  if (encoding == "binary" || encoding == "binary_compressed") checkBinaryDoesNotReadAsHeader(in, path, body, remain);
  in.clear();
  in.seekg(static_cast<std::streamoff>(body));
  if (encoding == "binary") {
    if (remain < expected) throw IoError(path, truncated(expected, remain, "bytes of point data"));
    // PCL pads its binary files with up to a page of zeros; anything more, or
    // anything non-zero, is data the header does not account for.
    if (remain - expected >= record && !zeroPadding(in, body + expected, remain - expected))
      throw IoError(path, moreDataThanDeclared(points, "points"));
    return withinBudget(body + expected);
  }
  if (encoding == "binary_compressed") {
    unsigned char h[8];
    if (remain < 8 || !in.read(reinterpret_cast<char*>(h), 8))
      throw IoError(path, truncated(8, remain, "bytes of compressed-size fields"));
    const auto le32 = [&](int at) {
      return static_cast<std::uint64_t>(h[at]) | (static_cast<std::uint64_t>(h[at + 1]) << 8) |
             (static_cast<std::uint64_t>(h[at + 2]) << 16) | (static_cast<std::uint64_t>(h[at + 3]) << 24);
    };
    const std::uint64_t compressed = le32(0), uncompressed = le32(4);
    if (compressed == 0) throw IoError(path, "corrupt: the compressed point data has size 0");
    if (remain < compressed + 8)
      throw IoError(path, truncated(compressed + 8, remain, "bytes of point data (compressed)"));
    if (uncompressed != expected)
      throw IoError(path, "corrupt: the compressed block expands to " + std::to_string(uncompressed) +
                              " bytes, but POINTS x record size is " + std::to_string(expected));
    // An LZF back-reference of 3 bytes expands to at most 264, so no honest
    // block grows by more than 88x; PCL would allocate the claim first.
    if (uncompressed > compressed * 88 + 64)
      throw IoError(path, "corrupt: " + std::to_string(compressed) + " compressed bytes cannot expand to the " +
                              std::to_string(uncompressed) + " bytes of " + std::to_string(points) +
                              " points that the header declares");
    return withinBudget(body + 8 + compressed);
  }
  throw IoError(path, "unknown PCD DATA encoding '" + encoding + "' (ascii, binary, binary_compressed)");
}

// PCL's PLY reader indexes its buffer by the header and asserts (aborting the
// program in Debian's build) when a layout surprises it: colour channels out
// of order, list properties on vertices, range grids with file-supplied
// indices, obj_info dimensions that disagree with the vertex count. Only
// layouts it handles correctly get through.
void checkPlyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open file");
  const std::uint64_t fileSize = fileSizeOf(in);
  if (fileSize == 0) throw IoError(path, "empty file (0 bytes): contains no points");
  std::string magic;
  if (!std::getline(in, magic) || (magic != "ply" && magic != "ply\r"))
    throw IoError(path, "not a PLY file: it does not start with 'ply'");
  const auto lines = headerLines(in, path, "end_header", "PLY");
  const auto body = static_cast<std::uint64_t>(in.tellg());

  std::vector<PlyElement> elements;
  std::string format;
  std::uint64_t dims[2] = {0, 0};  // obj_info num_cols, num_rows
  bool haveDims[2] = {false, false};
  for (const auto& line : lines) {
    const auto t = tokens(line);
    const auto bad = [&](const char* why) { return IoError(path, std::string(why) + ": '" + line.substr(0, 60) + "'"); };
    if (t.empty() || t[0] == "comment" || t[0] == "end_header") continue;
    if (t[0] == "obj_info") {
      for (int d = 0; d < 2; ++d) {
        if (t.size() < 2 || t[1] != (d ? "num_rows" : "num_cols")) continue;
        if (t.size() < 3 || !parseU64(t[2], dims[d])) throw bad("invalid PLY obj_info line");
        haveDims[d] = true;
      }
    } else if (t[0] == "format") {
      if (t.size() != 3 || t[2] != "1.0") throw bad("unsupported PLY format line");
      format = t[1];
    } else if (t[0] == "element") {
      if (elements.size() > 1000 || t.size() != 3) throw bad("invalid PLY element line");
      elements.push_back({t[1], 0, 0, true, {}});
      if (!parseU64(t[2], elements.back().count)) throw bad("invalid PLY element line");
      if (t[1] == "range_grid")
        throw IoError(path, "PLY range_grid elements (PCL's organized PLY) are not supported; "
                            "save organized clouds as PCD");
      if (t[1] == "vertex" && std::count_if(elements.begin(), elements.end(),
                                            [](const PlyElement& e) { return e.name == "vertex"; }) > 1)
        throw IoError(path, "PLY file has two vertex elements");
    } else if (t[0] == "property" && !elements.empty()) {
      PlyElement& e = elements.back();
      const bool list = t.size() == 5 && t[1] == "list";
      if (list ? (plyTypeSize(t[2]) == 0 || plyTypeSize(t[3]) == 0) : (t.size() != 3 || plyTypeSize(t[1]) == 0))
        throw bad("invalid PLY property line");
      if (list && e.name == "vertex") throw bad("PLY list properties on vertices are not supported");
      e.fixed = e.fixed && !list;
      e.record += list ? 0 : plyTypeSize(t[1]);
      e.props.emplace_back(list ? "list" : t[1], t.back());
    } else {
      throw bad("invalid PLY header line");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw IoError(path, "unknown PLY format '" + format + "'");
  const auto vertex = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end() || vertex->count == 0) throw IoError(path, "contains no points (no vertex element)");
  const auto& props = vertex->props;
  const auto named = [&](const std::string& n) {
    return std::find_if(props.begin(), props.end(), [&](const auto& p) { return p.second == n; });
  };
  for (const char* need : {"x", "y", "z"})
    if (named(need) == props.end()) throw IoError(path, std::string("PLY file has no '") + need + "' vertex property");
  // uchar colour must be red, green, blue in a row: PCL packs the three into
  // one field, and writes it when it meets blue.
  std::vector<std::size_t> at;
  std::string order;
  for (std::size_t i = 0; i < props.size(); ++i) {
    const auto& [type, name] = props[i];
    const bool uchar = type == "uchar" || type == "uint8";
    const std::string base = name.rfind("diffuse_", 0) == 0 ? name.substr(8) : name;
    if (uchar && (base == "red" || base == "green" || base == "blue")) at.push_back(i), order += base + " ";
    if (uchar && name == "alpha" && at.size() != 3)
      throw IoError(path, "PLY vertex property 'alpha' must follow uchar red, green and blue");
  }
  if (!at.empty() && (order != "red green blue " || at[2] != at[0] + 2))
    throw IoError(path, "PLY uchar colour properties must be red, green, blue, once each and in this order");
  if ((haveDims[0] || haveDims[1]) && !(haveDims[0] && haveDims[1] && dims[0] * dims[1] == vertex->count))
    throw IoError(path, "PLY obj_info num_cols x num_rows does not match the " + std::to_string(vertex->count) +
                            " vertices");

  const std::uint64_t remain = fileSize - std::min(fileSize, body);
  if (format == "ascii") {
    std::uint64_t before = 0;  // lines of the elements stored ahead of the vertices
    for (auto e = elements.begin(); e != vertex; ++e) before += e->count;
    // The lines ahead of the vertices are skipped; each vertex line must
    // hold one number per property (PCL turns "1 x 3" into a silent NaN).
    if (checkAsciiBody(in, path, before, 0, 0) < before)
      throw IoError(path, truncated(vertex->count, 0, "vertex lines"));
    const std::uint64_t found = checkAsciiBody(in, path, vertex->count, vertex->props.size(), lines.size() + 2 + before);
    if (found < vertex->count) throw IoError(path, truncated(vertex->count, found, "vertex lines"));
    if (vertex + 1 == elements.end() && moreLinesFollow(in))
      throw IoError(path, moreDataThanDeclared(vertex->count, "vertices"));
    return;
  }
  std::uint64_t before = 0;  // bytes of the elements stored ahead of the vertices
  for (auto e = elements.begin(); e != vertex; ++e) {
    if (!e->fixed || e->count > (1ull << 40)) return;  // size unknown without parsing
    before += e->count * e->record;
  }
  const std::uint64_t avail = remain - std::min(remain, before), record = vertex->record;
  if (vertex->count > avail / record)
    throw IoError(path, truncated(vertex->count > ~0ull / record ? ~0ull : vertex->count * record, avail,
                                  "bytes of vertex data"));
  if (vertex + 1 == elements.end() && avail - vertex->count * record >= record)
    throw IoError(path, moreDataThanDeclared(vertex->count, "vertices"));
  checkReaderAllocation(path, vertex->count * (record + 20), std::to_string(vertex->count) + " vertices");
  in.seekg(static_cast<std::streamoff>(body + before));
  checkPlyByteOrder(in, path, format, *vertex);
}


}  // namespace orchard
