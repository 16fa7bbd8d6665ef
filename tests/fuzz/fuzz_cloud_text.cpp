// XYZ/TXT/CSV text clouds through orchard::loadCloud: delimiter, header and column detection (the reader looks at the content, not at which of the three extensions it has).
#include "fuzz_common.h"
#include "io/cloud_io.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.xyz");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadCloud(path); });
}
