#pragma once
// Provenance recorded in every result and export: what produced it, from what.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace orchard {

std::string orchardVersion();    // e.g. "0.1.0"
std::string orchardGitCommit();  // short commit the binary was configured at, or "unknown"
std::string utcTimestamp();      // ISO 8601, seconds
// FNV-1a 64-bit of a file's bytes as 16 hex digits (cheap identity, not security).
std::string fileHash(const std::string& path);
// {"orchardlab_version", "git_commit", "date", "inputs": [{"file", "fnv1a64"}]}
nlohmann::json provenanceJson(const std::vector<std::string>& inputs);

}  // namespace orchard
