// Camera intrinsics, OpenCV FileStorage YAML form, through orchard::loadIntrinsics.
#include "fuzz_common.h"
#include "rgbd/rgbd_io.h"

ORCHARD_FUZZ_MAX_LEN(16384);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.intrinsics.yaml");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::validateIntrinsics(orchard::loadIntrinsics(path), path); });
}
