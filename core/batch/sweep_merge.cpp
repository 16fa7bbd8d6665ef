#include "batch/sweep_merge.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "batch/shard.h"
#include "framework/errors.h"

namespace orchard {
namespace {

struct SweepPart {
  std::string name;
  std::vector<std::string> header;  // "# key: value" lines but date and shard
  std::string date;                 // the first part's, for the merged header
  Shard shard;
  bool sharded = false;
  std::string columns;
  std::vector<std::pair<double, std::string>> rows;
};

SweepPart parsePart(const std::string& name, const std::string& text) {
  SweepPart p;
  p.name = name;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.rfind("# ", 0) == 0) {
      if (line.rfind("# date: ", 0) == 0) p.date = line;
      else if (line.rfind("# shard: ", 0) == 0) {
        try {
          p.shard = parseShard(line.substr(9));
        } catch (const ParamError& e) {
          throw IoError(name, std::string("shard line: ") + e.what());
        }
        p.sharded = true;
      } else p.header.push_back(line);
      continue;
    }
    if (p.columns.empty()) {
      p.columns = line;
      continue;
    }
    char* end = nullptr;
    const double value = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || *end != ',') throw IoError(name, "row '" + line.substr(0, 40) + "' has no value first");
    p.rows.emplace_back(value, line);
  }
  if (p.columns.empty()) throw IoError(name, "not a sweep CSV (no column header; written by `sweep --out`)");
  return p;
}

}  // namespace

std::string mergeSweepCsv(const std::vector<std::pair<std::string, std::string>>& texts) {
  if (texts.empty()) throw Error("merge --sweep: give the parts of a sweep");
  std::vector<SweepPart> parts;
  for (const auto& [name, text] : texts) parts.push_back(parsePart(name, text));
  const SweepPart& first = parts.front();
  std::set<std::size_t> shards;
  for (const SweepPart& p : parts) {
    if (p.header != first.header) throw IoError(p.name, "is another sweep than " + first.name + " (its header differs)");
    if (p.columns != first.columns) throw IoError(p.name, "has other columns than " + first.name);
    if (!p.sharded) throw IoError(p.name, "is not a shard of a sweep (no '# shard: I/N' line; `sweep --shard`)");
    if (p.shard.count != first.shard.count)
      throw IoError(p.name, "is shard " + p.shard.text() + ", " + first.name + " of " + first.shard.text());
    if (!shards.insert(p.shard.index).second) throw IoError(p.name, "repeats shard " + p.shard.text());
  }
  for (std::size_t i = 0; i < first.shard.count; ++i)
    if (!shards.count(i))
      throw IoError(first.name, "shard " + std::to_string(i) + "/" + std::to_string(first.shard.count) +
                                    " of this sweep is not among the parts given");
  std::vector<std::pair<double, std::string>> rows;
  for (const SweepPart& p : parts) rows.insert(rows.end(), p.rows.begin(), p.rows.end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::ostringstream out;
  for (const std::string& h : first.header) {
    out << h << "\n";
    if (h.rfind("# git_commit: ", 0) == 0 && !first.date.empty()) out << first.date << "\n";  // where it was
  }
  out << first.columns << "\n";
  for (const auto& [value, line] : rows) out << line << "\n";
  return out.str();
}

}  // namespace orchard
