#include "framework/provenance.h"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "framework/errors.h"
#include "io/bag/bag_frames.h"
#include "framework/input_limits.h"

namespace orchard {

std::string orchardVersion() { return ORCHARD_VERSION; }
std::string orchardGitCommit() { return ORCHARD_GIT_COMMIT; }

std::string utcTimestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string fileHash(const std::string& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open file");
  std::uint64_t h = 0xcbf29ce484222325ull;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 0x100000001b3ull;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

nlohmann::json provenanceJson(const std::vector<std::string>& inputs) {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : inputs) {
    // A recording's message is named by its bag, topic and stamp; hashing the
    // whole bag for each of its frames would read it once per frame.
    if (bag::isBagFrameRef(f)) files.push_back({{"file", f}});
    else files.push_back({{"file", f}, {"fnv1a64", fileHash(f)}});
  }
  return {{"orchardlab_version", orchardVersion()},
          {"git_commit", orchardGitCommit()},
          {"date", utcTimestamp()},
          {"inputs", files}};
}

}  // namespace orchard
