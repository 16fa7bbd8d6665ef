#include "batch/shard.h"

#include <cerrno>
#include <cstdlib>

#include "framework/errors.h"

namespace orchard {
namespace {

// A decimal whole number and nothing else ("3", not "+3", "0x3" or "3.0").
bool parseCount(const std::string& s, std::size_t& out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  out = std::strtoul(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parseCount(text.substr(0, slash), s.index) ||
      !parseCount(text.substr(slash + 1), s.count))
    throw ParamError("--shard: '" + text + "' is not I/N (e.g. 0/8: the first of 8 shards)");
  if (s.count == 0) throw ParamError("--shard: " + text + " has no shards (N must be at least 1)");
  if (s.index >= s.count)
    throw ParamError("--shard: " + text + " is outside 0.." + std::to_string(s.count - 1) +
                     " (shards count from 0, as a Slurm array's task ids do)");
  return s;
}

}  // namespace orchard
