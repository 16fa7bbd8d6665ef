#include "cli_common.h"

#include <algorithm>
#include <iostream>

#include "framework/atomic_file.h"
#include "framework/builtin_presets.h"

namespace orchard::cli {

void ParamOptions::add(CLI::App& cmd) {
  cmd.add_option("--preset", presets, "Preset JSON file or built-in name (e.g. paper); repeatable");
  cmd.add_option("--set", assignments, "Override one parameter: key=value (see `params`); repeatable");
  cmd.add_option("--seed", seed, "Seed of every random choice (same as --set seed=N)");
}

ParamSet ParamOptions::build(const ParamSet& defaults, const std::string& pipeline) const {
  ParamSet p = defaults;
  for (const auto& preset : presets) applyPreset(p, pipeline, preset);
  for (const auto& kv : assignments) p.setAssignment(kv);
  if (seed >= 0) p.set("seed", static_cast<double>(seed));
  return p;
}

void writeOutput(const std::string& path, const std::string& text) {
  if (path == "-") std::cout << text;
  else writeFileAtomically(path, text);
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace orchard::cli
