# Generates a C++ source holding every preset in resources/presets, so the CLI
# and GUI find built-in presets by name wherever the binary runs.
# Usage: cmake -DPRESET_DIR=... -DOUTPUT=... -P EmbedPresets.cmake
file(GLOB _presets "${PRESET_DIR}/*.json")
list(SORT _presets)
set(_body "")
foreach(_f IN LISTS _presets)
  get_filename_component(_name "${_f}" NAME_WE)
  file(READ "${_f}" _text)
  string(APPEND _body "    {\"${_name}\", R\"orchard_preset(${_text})orchard_preset\"},\n")
endforeach()
file(WRITE "${OUTPUT}.new" "// Generated from resources/presets by cmake/EmbedPresets.cmake; do not edit.\n#include \"framework/builtin_presets.h\"\n\nnamespace orchard {\nconst std::vector<std::pair<std::string, std::string>>& builtinPresets() {\n  static const std::vector<std::pair<std::string, std::string>> presets{\n${_body}  };\n  return presets;\n}\n}  // namespace orchard\n")
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
