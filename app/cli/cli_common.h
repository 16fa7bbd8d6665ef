#pragma once
// Pieces every CLI command shares: parameter options (--preset, --set, --seed)
// and writing outputs.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/params.h"

namespace orchard::cli {

struct ParamOptions {
  std::vector<std::string> presets;
  std::vector<std::string> assignments;
  long long seed = -1;
  void add(CLI::App& cmd);
  // Defaults, then presets in order, then --set, then --seed.
  ParamSet build(const ParamSet& defaults, const std::string& pipeline) const;
};

// Writes text to a file atomically, or to stdout for "-".
void writeOutput(const std::string& path, const std::string& text);
// "results.json" -> "json"
std::string extensionOf(const std::string& path);

void addTrunkCommands(CLI::App& app);
void addToolCommands(CLI::App& app);

}  // namespace orchard::cli
