#include "cli_common.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "framework/atomic_file.h"
#include "annotation/frame_truth.h"
#include "framework/builtin_presets.h"
#include "framework/errors.h"

namespace orchard::cli {

void ParamOptions::add(CLI::App& cmd) {
  cmd.add_option("--preset", presets, "Preset JSON file or built-in name (e.g. paper); repeatable");
  cmd.add_option("--set", assignments, "Override one parameter: key=value (see `params`); repeatable");
  cmd.add_option("--seed", seed, "Seed of every random choice (same as --set seed=N)");
}

ParamSet ParamOptions::build(const ParamSet& defaults, const std::string& pipeline, bool lenient) const {
  ParamSet p = defaults;
  for (const auto& preset : presets) {
    try {
      applyPreset(p, pipeline, preset);
    } catch (const ParamError&) {
      if (!lenient) throw;
    }
  }
  for (const auto& kv : assignments)
    if (!lenient || p.has(kv.substr(0, kv.find('=')))) p.setAssignment(kv);
  if (seed >= 0 && !p.has("seed")) {
    if (lenient) return p;
    throw ParamError("--seed: the " + pipeline + " pipeline makes no random choice (it has no seed parameter)");
  }
  if (seed >= 0) p.set("seed", static_cast<double>(seed));
  return p;
}

void writeOutput(const std::string& path, const std::string& text) {
  if (path == "-") std::cout << text;
  else writeFileAtomically(path, text);
}

Dataset datasetFromArgs(const std::vector<std::string>& args, const std::vector<std::string>& truths,
                        const std::string& pipeline) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (args.size() == 1 && (fs::is_directory(args[0], ec) || extensionOf(args[0]) == "json")) {
    if (!truths.empty()) throw Error("--gt cannot be combined with a dataset (" + args[0] + "): its file lists the ground truth");
    return openDataset(args[0], pipeline);
  }
  if (!truths.empty() && truths.size() != args.size())
    throw Error("--gt is given " + std::to_string(truths.size()) + " times for " + std::to_string(args.size()) +
                " frames; give one per frame, in order");
  Dataset d;
  d.path = "command line";
  d.pipeline = pipeline;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!truths.empty() && !fs::exists(truths[i], ec)) throw IoError(truths[i], "no such ground-truth file");
    d.frames.push_back({args[i], truths.empty() ? sidecarPathFor(args[i]) : truths[i]});
  }
  return d;
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace orchard::cli
