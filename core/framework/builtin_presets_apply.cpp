#include <filesystem>
#include <nlohmann/json.hpp>

#include "framework/builtin_presets.h"
#include "framework/errors.h"

namespace orchard {

void applyPreset(ParamSet& params, const std::string& pipeline, const std::string& nameOrPath) {
  if (std::filesystem::exists(nameOrPath)) {
    params.loadPreset(nameOrPath);
    return;
  }
  std::string known;
  for (const auto& [name, text] : builtinPresets()) {
    if (name.rfind(pipeline + "-", 0) != 0) continue;
    known += (known.empty() ? "" : ", ") + name;
    if (name == nameOrPath || name == pipeline + "-" + nameOrPath) {
      params.applyJson(nlohmann::json::parse(text), "built-in preset " + name);
      return;
    }
  }
  throw ParamError("preset '" + nameOrPath + "' is neither a file nor a built-in preset (" + known + ")");
}

}  // namespace orchard
