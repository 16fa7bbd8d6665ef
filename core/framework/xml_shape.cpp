#include "framework/xml_shape.h"

#include <cstring>
#include <vector>

#include "framework/errors.h"

namespace orchard {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool isNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
         static_cast<unsigned char>(c) >= 0x80;
}
bool isNameChar(char c) { return isNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

class Scan {
 public:
  Scan(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  [[noreturn]] void fail(const std::string& what, std::size_t at) const {
    throw IoError(path_, "not well-formed XML: " + what + " at offset " + std::to_string(at));
  }
  bool at(const char* lit) const { return s_.compare(i_, std::strlen(lit), lit) == 0; }
  bool end() const { return i_ >= s_.size(); }
  char peek() const { return end() ? '\0' : s_[i_]; }
  void skipSpace() {
    while (!end() && isSpace(s_[i_])) ++i_;
  }
  // Up to and past `close`, which must come.
  void skipPast(const char* close, const char* what) {
    const std::size_t from = i_, found = s_.find(close, i_);
    if (found == std::string::npos) fail(std::string(what) + " never closed", from);
    i_ = found + std::strlen(close);
  }
  std::string name(const char* what) {
    const std::size_t from = i_;
    if (!isNameStart(peek())) fail(std::string("no name for ") + what, from);
    while (!end() && isNameChar(s_[i_])) ++i_;
    return s_.substr(from, i_ - from);
  }
  // Text up to the next '<': entities must be complete and known.
  void text(bool outside) {
    while (!end() && s_[i_] != '<') {
      const char c = s_[i_];
      if (outside && !isSpace(c)) fail("text outside every element", i_);
      if (c == '&') entity();
      else ++i_;
    }
  }
  void entity() {
    const std::size_t from = i_, semi = s_.find(';', i_);
    if (semi == std::string::npos || semi - from > 12) fail("an '&' that starts no entity", from);
    const std::string e = s_.substr(from + 1, semi - from - 1);
    bool ok = e == "lt" || e == "gt" || e == "amp" || e == "quot" || e == "apos";
    if (!ok && e.size() >= 2 && e[0] == '#') {
      const bool hex = e[1] == 'x';
      ok = e.size() > (hex ? 2u : 1u);
      for (std::size_t k = hex ? 2 : 1; k < e.size() && ok; ++k) {
        const char d = e[k];
        ok = (d >= '0' && d <= '9') || (hex && ((d >= 'a' && d <= 'f') || (d >= 'A' && d <= 'F')));
      }
    }
    if (!ok) fail("unknown entity '&" + e + ";'", from);
    i_ = semi + 1;
  }
  // After "<name": attributes, then '>' or "/>". True when the element is empty.
  bool attributes() {
    for (;;) {
      const std::size_t before = i_;
      skipSpace();
      if (end()) fail("a tag never closed", before);
      if (at("/>")) return i_ += 2, true;
      if (peek() == '>') return ++i_, false;
      if (i_ == before) fail("no space before an attribute", i_);
      name("an attribute");
      skipSpace();
      if (peek() != '=') fail("an attribute without '='", i_);
      ++i_;
      skipSpace();
      const char quote = peek();
      if (quote != '"' && quote != '\'') fail("an attribute value without quotes", i_);
      const std::size_t open = i_++;
      while (!end() && s_[i_] != quote) {
        if (s_[i_] == '<') fail("'<' in an attribute value", i_);
        if (s_[i_] == '&') entity();
        else ++i_;
      }
      if (end()) fail("an attribute value never closed", open);
      ++i_;
    }
  }

  void document(int maxDepth) {
    if (at("\xEF\xBB\xBF")) i_ += 3;  // a UTF-8 byte order mark
    std::vector<std::pair<std::string, std::size_t>> open;  // element names and where they start
    bool anyElement = false;
    for (;;) {
      text(open.empty());
      if (end()) break;
      const std::size_t tag = i_;
      if (at("<!--")) {
        i_ += 4;
        skipPast("-->", "a comment");
      } else if (at("<?")) {
        i_ += 2;
        skipPast("?>", "a processing instruction");
      } else if (at("<!")) {
        fail("DOCTYPE or CDATA (no calibration file has them)", tag);
      } else if (at("</")) {
        i_ += 2;
        const std::string n = name("an end tag");
        skipSpace();
        if (peek() != '>') fail("an end tag never closed", tag);
        ++i_;
        if (open.empty()) fail("</" + n + "> closes no element", tag);
        if (open.back().first != n) fail("</" + n + "> where <" + open.back().first + "> is open", tag);
        open.pop_back();
      } else {
        ++i_;
        const std::string n = name("an element");
        anyElement = true;
        if (!attributes()) {
          if (static_cast<int>(open.size()) >= maxDepth)
            fail("elements nested deeper than " + std::to_string(maxDepth) + " levels", tag);
          open.emplace_back(n, tag);
        }
      }
    }
    if (!open.empty()) fail("<" + open.back().first + "> never closed", open.back().second);
    if (!anyElement) fail("no element", 0);
  }

 private:
  const std::string& s_;
  const std::string& path_;
  std::size_t i_ = 0;
};

}  // namespace

void requireXmlShape(const std::string& text, const std::string& path, int maxDepth) {
  Scan(text, path).document(maxDepth);
}

}  // namespace orchard
