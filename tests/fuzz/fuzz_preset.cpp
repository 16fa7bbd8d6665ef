// Parameter presets ({"pipeline", "params": {key: value}}) through
// ParamSet::loadPreset, applied to every registered pipeline's parameters.
#include "fuzz_common.h"
#include "framework/params.h"
#include "registry/pipelines.h"

ORCHARD_FUZZ_MAX_LEN(32768);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.preset.json");
  for (const orchard::PipelineInterface* pipeline : orchard::pipelines())
    orchard::fuzz::expectOnlyOrchardErrors([&] {
      orchard::ParamSet params = pipeline->defaultParams();
      params.loadPreset(path);
    });
  return 0;
}
