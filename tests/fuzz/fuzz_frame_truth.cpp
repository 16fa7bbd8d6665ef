// Ground-truth sidecars (NAME.truth.json, schema 1 and 2, every pipeline's part) through orchard::loadFrameTruth.
#include "fuzz_common.h"
#include "annotation/frame_truth.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "frame.truth.json");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadFrameTruth(path); });
}
