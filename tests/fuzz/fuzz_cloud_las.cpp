// LAS 1.0-1.4 clouds through orchard::loadCloud (OrchardLab's own reader): header, VLRs, point formats 0-10, scale and offset.
#include "fuzz_common.h"
#include "io/cloud_io.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.las");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadCloud(path); });
}
