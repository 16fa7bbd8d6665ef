// Dataset files (orchardlab-dataset.json) through orchard::loadDataset.
#include "fuzz_common.h"
#include "annotation/dataset.h"

ORCHARD_FUZZ_MAX_LEN(32768);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "orchardlab-dataset.json");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadDataset(path); });
}
