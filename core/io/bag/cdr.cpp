#include "io/bag/cdr.h"

#include <cstring>

#include "framework/errors.h"

namespace orchard::bag {
namespace {

class Reader {
 public:
  Reader(const std::vector<std::uint8_t>& bytes, const std::string& where) : b_(bytes), where_(where) {
    if (b_.size() < 4) fail("shorter than the CDR encapsulation header");
    if (b_[0] != 0 || (b_[1] != 0 && b_[1] != 1))
      fail("not CDR (encapsulation " + std::to_string(b_[0]) + " " + std::to_string(b_[1]) + ")");
    little_ = b_[1] == 1;
    pos_ = 4;
  }
  template <class T>
  T get() {
    align(sizeof(T));
    need(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, b_.data() + pos_, sizeof(T));
    if (!little_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, raw, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string string() {
    const std::uint32_t n = get<std::uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += n;
    if (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  std::vector<std::uint8_t> bytes() {
    const std::uint32_t n = get<std::uint32_t>();
    need(n);
    std::vector<std::uint8_t> v(b_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                b_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    return v;
  }
  std::uint32_t count(std::size_t minElementSize) {
    const std::uint32_t n = get<std::uint32_t>();
    if (static_cast<std::uint64_t>(n) * minElementSize > b_.size() - pos_)
      fail("a sequence of " + std::to_string(n) + " elements does not fit the message");
    return n;
  }
  MsgHeader header() {
    MsgHeader h;
    const std::int32_t sec = get<std::int32_t>();
    const std::uint32_t nsec = get<std::uint32_t>();
    h.stampNs = static_cast<std::int64_t>(sec) * 1000000000LL + nsec;
    h.frameId = string();
    return h;
  }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(where_, what); }

 private:
  void align(std::size_t n) { pos_ = 4 + (pos_ - 4 + n - 1) / n * n; }
  void need(std::size_t n) const {
    if (pos_ > b_.size() || n > b_.size() - pos_)
      fail("the message is cut short (needs " + std::to_string(n) + " bytes at " + std::to_string(pos_) + " of " +
           std::to_string(b_.size()) + ")");
  }
  const std::vector<std::uint8_t>& b_;
  const std::string& where_;
  std::size_t pos_ = 0;
  bool little_ = true;
};

class Writer {
 public:
  Writer() : b_{0, 1, 0, 0} {}
  template <class T>
  void put(T v) {
    while ((b_.size() - 4) % sizeof(T)) b_.push_back(0);
    const auto* raw = reinterpret_cast<const std::uint8_t*>(&v);
    b_.insert(b_.end(), raw, raw + sizeof(T));
  }
  void string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  void bytes(const std::vector<std::uint8_t>& v) {
    put<std::uint32_t>(static_cast<std::uint32_t>(v.size()));
    b_.insert(b_.end(), v.begin(), v.end());
  }
  void header(const MsgHeader& h) {
    std::int64_t sec = h.stampNs / 1000000000LL, nsec = h.stampNs % 1000000000LL;
    if (nsec < 0) sec -= 1, nsec += 1000000000LL;
    put<std::int32_t>(static_cast<std::int32_t>(sec));
    put<std::uint32_t>(static_cast<std::uint32_t>(nsec));
    string(h.frameId);
  }
  std::vector<std::uint8_t> done() { return std::move(b_); }

 private:
  std::vector<std::uint8_t> b_;
};

}  // namespace

void decodeCdr(const std::vector<std::uint8_t>& bytes, PointCloud2Msg& m, const std::string& where) {
  Reader r(bytes, where);
  m.header = r.header();
  m.height = r.get<std::uint32_t>();
  m.width = r.get<std::uint32_t>();
  const std::uint32_t fields = r.count(13);  // name length, offset, datatype, count
  m.fields.resize(fields);
  for (PointField& f : m.fields) {
    f.name = r.string();
    f.offset = r.get<std::uint32_t>();
    f.datatype = r.get<std::uint8_t>();
    f.count = r.get<std::uint32_t>();
  }
  m.bigEndian = r.get<std::uint8_t>() != 0;
  m.pointStep = r.get<std::uint32_t>();
  m.rowStep = r.get<std::uint32_t>();
  m.data = r.bytes();
  m.dense = r.get<std::uint8_t>() != 0;
}

void decodeCdr(const std::vector<std::uint8_t>& bytes, ImageMsg& m, const std::string& where) {
  Reader r(bytes, where);
  m.header = r.header();
  m.height = r.get<std::uint32_t>();
  m.width = r.get<std::uint32_t>();
  m.encoding = r.string();
  m.bigEndian = r.get<std::uint8_t>() != 0;
  m.step = r.get<std::uint32_t>();
  m.data = r.bytes();
}

void decodeCdr(const std::vector<std::uint8_t>& bytes, CompressedImageMsg& m, const std::string& where) {
  Reader r(bytes, where);
  m.header = r.header();
  m.format = r.string();
  m.data = r.bytes();
}

void decodeCdr(const std::vector<std::uint8_t>& bytes, CameraInfoMsg& m, const std::string& where) {
  Reader r(bytes, where);
  m.header = r.header();
  m.height = r.get<std::uint32_t>();
  m.width = r.get<std::uint32_t>();
  m.distortionModel = r.string();
  m.d.resize(r.count(8));
  for (double& v : m.d) v = r.get<double>();
  for (double& v : m.k) v = r.get<double>();
  for (double& v : m.r) v = r.get<double>();
  for (double& v : m.p) v = r.get<double>();
  // binning and region of interest follow; nothing here uses them.
}

std::int64_t cdrStampNs(const std::uint8_t* bytes, std::size_t size, const std::string& where) {
  if (size < 12) throw IoError(where, "the message is too short for a header");
  const std::vector<std::uint8_t> head(bytes, bytes + 12);
  Reader r(head, where);
  const std::int32_t sec = r.get<std::int32_t>();
  const std::uint32_t nsec = r.get<std::uint32_t>();
  return static_cast<std::int64_t>(sec) * 1000000000LL + nsec;
}

std::vector<std::uint8_t> encodeCdr(const PointCloud2Msg& m) {
  Writer w;
  w.header(m.header);
  w.put(m.height);
  w.put(m.width);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.fields.size()));
  for (const PointField& f : m.fields) {
    w.string(f.name);
    w.put(f.offset);
    w.put(f.datatype);
    w.put(f.count);
  }
  w.put<std::uint8_t>(m.bigEndian);
  w.put(m.pointStep);
  w.put(m.rowStep);
  w.bytes(m.data);
  w.put<std::uint8_t>(m.dense);
  return w.done();
}

std::vector<std::uint8_t> encodeCdr(const ImageMsg& m) {
  Writer w;
  w.header(m.header);
  w.put(m.height);
  w.put(m.width);
  w.string(m.encoding);
  w.put<std::uint8_t>(m.bigEndian);
  w.put(m.step);
  w.bytes(m.data);
  return w.done();
}

std::vector<std::uint8_t> encodeCdr(const CompressedImageMsg& m) {
  Writer w;
  w.header(m.header);
  w.string(m.format);
  w.bytes(m.data);
  return w.done();
}

std::vector<std::uint8_t> encodeCdr(const CameraInfoMsg& m) {
  Writer w;
  w.header(m.header);
  w.put(m.height);
  w.put(m.width);
  w.string(m.distortionModel);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.d.size()));
  for (double v : m.d) w.put(v);
  for (double v : m.k) w.put(v);
  for (double v : m.r) w.put(v);
  for (double v : m.p) w.put(v);
  w.put<std::uint32_t>(1), w.put<std::uint32_t>(1);  // binning
  for (int i = 0; i < 4; ++i) w.put<std::uint32_t>(0);  // roi
  w.put<std::uint8_t>(0);
  return w.done();
}

}  // namespace orchard::bag
