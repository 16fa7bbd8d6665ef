#pragma once
// Presets shipped in resources/presets, compiled in (cmake/EmbedPresets.cmake).
#include <string>
#include <utility>
#include <vector>

#include "framework/params.h"

namespace orchard {

// (name, JSON text) pairs; name is the file name without extension.
const std::vector<std::pair<std::string, std::string>>& builtinPresets();

// Applies a preset given as a file path or as a built-in name ("trunks-paper"
// or, within a pipeline, just "paper"). Throws ParamError/IoError.
void applyPreset(ParamSet& params, const std::string& pipeline, const std::string& nameOrPath);

}  // namespace orchard
