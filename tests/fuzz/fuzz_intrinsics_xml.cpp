// Camera intrinsics as XML through orchard::loadIntrinsics: the PCL grabber's form and OpenCV's <opencv_storage> (chosen by content).
#include "fuzz_common.h"
#include "rgbd/rgbd_io.h"

ORCHARD_FUZZ_MAX_LEN(16384);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "input.xml");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadIntrinsics(path); });
}
