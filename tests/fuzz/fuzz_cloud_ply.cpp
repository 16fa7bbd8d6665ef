// PLY clouds (ascii, binary little/big endian) through orchard::loadCloud: the header pre-flight check, then PCL.
#include "fuzz_common.h"
#include "io/cloud_io.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.ply");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadCloud(path); });
}
