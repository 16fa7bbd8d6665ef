// The YAML subset of calibration files (see calibration_tree.h), parsed line
// by line: each block node is the run of lines at one indentation, a flow
// collection is gathered over lines until its brackets close. Every loop
// consumes a line or a character, so the parser always ends; recursion is
// bounded by kMaxDepth.
#include <algorithm>
#include <string>
#include <vector>

#include "framework/calibration_tree.h"
#include "framework/errors.h"

namespace orchard {
namespace {

constexpr int kMaxDepth = 64;

struct Line {
  int number;  // 1-based
  int indent;  // leading spaces
  std::string text;  // after the indentation, comment and trailing blanks removed
};

bool blank(char c) { return c == ' ' || c == '\t'; }

// A comment starts at '#' at the line's start or after a blank, outside quotes.
std::string withoutComment(const std::string& s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || blank(s[i - 1]))) {
      return s.substr(0, i);
    }
  }
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() && (blank(s.back()) || s.back() == '\r')) s.pop_back();
  return s;
}

std::string trimLeft(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size() && blank(s[i])) ++i;
  return s.substr(i);
}

class YamlParser {
 public:
  YamlParser(const std::string& path, const std::string& text) : path_(path) { split(text); }

  CalibNode document() {
    if (lines_.empty()) throw IoError(path_, "no keys: the file holds no calibration");
    if (lines_.front().indent != 0) fail(lines_.front(), "the top level must start at the first column");
    const char first = lines_.front().text[0];
    if (first == '{' || first == '[') {  // a flow document: FileStorage's JSON, or YAML in braces
      std::string all;
      for (const Line& l : lines_) all += l.text + ' ';
      std::size_t at = 0;
      CalibNode root = flow(all, at, lines_.front().number, 1);
      skipBlanks(all, at);
      if (at != all.size()) fail(lines_.front(), "unexpected '" + all.substr(at, 20) + "' after the closing bracket");
      return root;
    }
    CalibNode root = block(0, 0);
    if (pos_ < lines_.size()) fail(lines_[pos_], "expected 'key: value', found '" + lines_[pos_].text.substr(0, 40) + "'");
    return root;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw IoError(path_, "line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const Line& l, const std::string& what) const { fail(l.number, what); }

  void split(const std::string& text) {
    std::size_t start = 0;
    int number = 0;
    bool inDocument = false;  // after "---", or at the first content line
    while (start <= text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string raw = text.substr(start, end - start);
      start = end + 1;
      ++number;
      std::size_t indent = 0;
      while (indent < raw.size() && raw[indent] == ' ') ++indent;
      const std::string rest = trimRight(withoutComment(raw.substr(indent)));
      if (rest.empty()) continue;
      if (rest[0] == '\t') fail(number, "a tab in the indentation (YAML indents with spaces)");
      if (indent == 0 && rest[0] == '%') {
        if (inDocument) fail(number, "a directive inside the document");
        continue;  // %YAML:1.0 (OpenCV's spelling) or %YAML 1.2
      }
      if (indent == 0 && (rest == "---" || rest.rfind("--- ", 0) == 0)) {
        if (inDocument) fail(number, "a second document (\"---\"): a calibration file holds one");
        inDocument = true;
        if (rest.size() > 3) fail(number, "content after \"---\" on the same line");
        continue;
      }
      if (indent == 0 && rest == "...") break;  // end of the document
      inDocument = true;
      if (indent > 10000) fail(number, "indented beyond 10000 columns");
      lines_.push_back({number, static_cast<int>(indent), rest});
    }
  }

  static bool isItem(const Line& l) { return l.text == "-" || l.text.rfind("- ", 0) == 0; }

  // The end of a "key:" at the start of `s` (the colon's index), or npos. A
  // colon counts when a blank or the end of the text follows it, as in YAML
  // ("http://x" is a scalar); quoted keys are allowed.
  static std::size_t keyColon(const std::string& s) {
    if (s.empty() || s[0] == '[' || s[0] == '{' || (s[0] == '-' && (s.size() == 1 || s[1] == ' '))) return std::string::npos;
    std::size_t i = 0;
    if (s[0] == '"' || s[0] == '\'') {
      const std::size_t close = s.find(s[0], 1);
      if (close == std::string::npos) return std::string::npos;
      i = close + 1;
      while (i < s.size() && blank(s[i])) ++i;
      return i < s.size() && s[i] == ':' && (i + 1 == s.size() || blank(s[i + 1])) ? i : std::string::npos;
    }
    for (; i < s.size(); ++i)
      if (s[i] == ':' && (i + 1 == s.size() || blank(s[i + 1]))) return i;
    return std::string::npos;
  }

  static std::string keyText(const std::string& s, std::size_t colon) {
    std::string k = trimRight(s.substr(0, colon));
    if (k.size() >= 2 && (k[0] == '"' || k[0] == '\'') && k.back() == k[0]) k = k.substr(1, k.size() - 2);
    return k;
  }

  // The block node whose lines start at column `indent`: a sequence when the
  // first line is an item, a map otherwise.
  CalibNode block(int indent, int depth) {
    if (depth > kMaxDepth) fail(lines_[pos_], "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    return isItem(lines_[pos_]) ? sequence(indent, depth) : map(indent, depth);
  }

  CalibNode map(int indent, int depth) {
    CalibNode node;
    node.kind = CalibNode::Kind::Map;
    node.line = lines_[pos_].number;
    while (pos_ < lines_.size() && lines_[pos_].indent == indent && !isItem(lines_[pos_])) {
      const Line& l = lines_[pos_];
      const std::size_t colon = keyColon(l.text);
      if (colon == std::string::npos) fail(l, "expected 'key: value', found '" + l.text.substr(0, 40) + "'");
      const std::string key = keyText(l.text, colon);
      if (key.empty()) fail(l, "a key is empty");
      for (const auto& e : node.entries)
        if (e.first == key) fail(l, "key \"" + key.substr(0, 40) + "\" appears twice (first on line " +
                                        std::to_string(e.second.line) + ")");
      ++pos_;
      CalibNode value = valueAfter(trimLeft(l.text.substr(colon + 1)), indent, l.number, true, depth);
      node.entries.emplace_back(key, std::move(value));
    }
    if (pos_ < lines_.size() && lines_[pos_].indent > indent) fail(lines_[pos_], "unexpected indentation");
    return node;
  }

  CalibNode sequence(int indent, int depth) {
    CalibNode node;
    node.kind = CalibNode::Kind::Seq;
    node.line = lines_[pos_].number;
    while (pos_ < lines_.size() && lines_[pos_].indent == indent && isItem(lines_[pos_])) {
      Line& l = lines_[pos_];
      const std::string after = l.text.size() > 1 ? l.text.substr(2) : std::string();
      const std::string content = trimLeft(after);
      const int column = indent + 2 + static_cast<int>(after.size() - content.size());
      if (!content.empty() && (keyColon(content) != std::string::npos || content == "-" ||
                               content.rfind("- ", 0) == 0)) {
        // "- key: value" or "- - item": the item is a block node that starts
        // at the content's column, so re-read this line as its first line.
        l.indent = column;
        l.text = content;
        node.items.push_back(block(column, depth + 1));
      } else {
        ++pos_;
        node.items.push_back(valueAfter(content, indent, l.number, false, depth));
      }
    }
    if (pos_ < lines_.size() && lines_[pos_].indent > indent) fail(lines_[pos_], "unexpected indentation");
    return node;
  }

  // The value written after "key:" or "- " on line `number`, whose owner is
  // at column `indent`: inline text, a flow collection that may continue on
  // more-indented lines, or (nothing inline) the block below.
  CalibNode valueAfter(std::string text, int indent, int number, bool inMap, int depth) {
    if (!text.empty() && text[0] == '!') {  // a tag: OpenCV's !!opencv-matrix; the keys tell what it is
      std::size_t end = 0;
      while (end < text.size() && !blank(text[end])) ++end;
      text = trimLeft(text.substr(end));
    }
    if (!text.empty() && (text[0] == '&' || text[0] == '*'))
      fail(number, "anchors and aliases (& *) are not read in calibration files");
    if (!text.empty() && (text[0] == '|' || text[0] == '>'))
      fail(number, "block scalars (| >) are not read in calibration files");
    if (text.empty()) {
      if (pos_ < lines_.size() && lines_[pos_].indent > indent) return block(lines_[pos_].indent, depth + 1);
      // "key:" followed by "- item" lines at the key's own column (YAML allows it).
      if (inMap && pos_ < lines_.size() && lines_[pos_].indent == indent && isItem(lines_[pos_]))
        return sequence(indent, depth + 1);
      CalibNode null;
      null.line = number;
      return null;
    }
    if (text[0] == '[' || text[0] == '{') return flowFrom(text, indent, number, depth);
    CalibNode scalar = inlineScalar(text, number);
    return scalar;
  }

  CalibNode inlineScalar(const std::string& text, int number) const {
    CalibNode node;
    node.kind = CalibNode::Kind::Scalar;
    node.line = number;
    if (text[0] == '"' || text[0] == '\'') {
      if (text.size() < 2 || text.back() != text[0]) fail(number, "a quoted value must end on its line");
      node.scalar = text.substr(1, text.size() - 2);
      node.quoted = true;
      return node;
    }
    if (keyColon(text) != std::string::npos) fail(number, "a second 'key:' on one line");
    node.scalar = text;
    return node;
  }

  // Gathers a flow collection from `first` and the following lines (each
  // more indented than the owner) until its brackets balance, then parses it.
  CalibNode flowFrom(const std::string& first, int indent, int number, int depth) {
    std::string text = first;
    int open = 0;
    char quote = 0;
    auto scan = [&](const std::string& s) {
      for (char c : s) {
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '[' || c == '{') {
          ++open;
        } else if (c == ']' || c == '}') {
          --open;
        }
      }
    };
    scan(first);
    while (open > 0) {
      if (quote) fail(number, "a quoted value must end on its line");
      if (pos_ >= lines_.size() || lines_[pos_].indent <= indent)
        fail(number, std::string("the ") + first[0] + " opened here is never closed");
      text += ' ';
      text += lines_[pos_].text;
      scan(lines_[pos_].text);
      ++pos_;
    }
    std::size_t at = 0;
    CalibNode node = flow(text, at, number, depth + 1);
    while (at < text.size() && blank(text[at])) ++at;
    if (at != text.size()) fail(number, "unexpected '" + text.substr(at, 20) + "' after a closed bracket");
    return node;
  }

  void skipBlanks(const std::string& s, std::size_t& at) const {
    while (at < s.size() && blank(s[at])) ++at;
  }

  // One flow node at s[at]: [ ... ], { ... }, a quoted or a plain scalar.
  CalibNode flow(const std::string& s, std::size_t& at, int number, int depth) {
    if (depth > kMaxDepth) fail(number, "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    skipBlanks(s, at);
    if (at >= s.size()) fail(number, "a value is missing");
    CalibNode node;
    node.line = number;
    const char c = s[at];
    if (c == '[' || c == '{') {
      const bool isMap = c == '{';
      const char close = isMap ? '}' : ']';
      node.kind = isMap ? CalibNode::Kind::Map : CalibNode::Kind::Seq;
      ++at;
      for (;;) {
        skipBlanks(s, at);
        if (at >= s.size()) fail(number, std::string("missing '") + close + "'");
        if (s[at] == close) {
          ++at;
          return node;
        }
        if (isMap) {
          CalibNode key = flowScalar(s, at, number, true);
          skipBlanks(s, at);
          if (at >= s.size() || s[at] != ':') fail(number, "expected ':' after the key \"" + key.scalar.substr(0, 40) + "\"");
          ++at;
          for (const auto& e : node.entries)
            if (e.first == key.scalar) fail(number, "key \"" + key.scalar.substr(0, 40) + "\" appears twice");
          node.entries.emplace_back(key.scalar, flow(s, at, number, depth + 1));
        } else {
          node.items.push_back(flow(s, at, number, depth + 1));
        }
        skipBlanks(s, at);
        if (at < s.size() && s[at] == ',') {
          ++at;
        } else if (at >= s.size() || s[at] != close) {
          fail(number, std::string("expected ',' or '") + close + "'");
        }
      }
    }
    return flowScalar(s, at, number, false);
  }

  // A scalar inside [ ] or { }: it ends at ',', ']' or '}' (and, for a key,
  // at ':').
  CalibNode flowScalar(const std::string& s, std::size_t& at, int number, bool key) const {
    skipBlanks(s, at);
    CalibNode node;
    node.kind = CalibNode::Kind::Scalar;
    node.line = number;
    if (at < s.size() && (s[at] == '"' || s[at] == '\'')) {
      const std::size_t close = s.find(s[at], at + 1);
      if (close == std::string::npos) fail(number, "a quoted value must end on its line");
      node.scalar = s.substr(at + 1, close - at - 1);
      node.quoted = true;
      at = close + 1;
      return node;
    }
    const std::size_t start = at;
    while (at < s.size() && s[at] != ',' && s[at] != ']' && s[at] != '}' && !(key && s[at] == ':') &&
           s[at] != '[' && s[at] != '{')
      ++at;
    if (at < s.size() && (s[at] == '[' || s[at] == '{')) fail(number, "a bracket inside a value");
    node.scalar = trimRight(s.substr(start, at - start));
    if (node.scalar.empty()) fail(number, key ? "a key is empty" : "a value is missing");
    return node;
  }

  const std::string& path_;
  std::vector<Line> lines_;
  std::size_t pos_ = 0;
};

}  // namespace

CalibNode parseCalibrationYaml(const std::string& path, const std::string& text) {
  return YamlParser(path, text).document();
}

}  // namespace orchard
