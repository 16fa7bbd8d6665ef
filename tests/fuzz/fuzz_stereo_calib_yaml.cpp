// Stereo calibration as OpenCV FileStorage YAML (stereoCalibrate's K1 D1 K2 D2 R T or stereoRectify's P1 P2 Q) through readStereoCalibration.
#include "fuzz_common.h"
#include "stereo/stereo_calibration.h"

ORCHARD_FUZZ_MAX_LEN(32768);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "rig.yaml");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::stereo::readStereoCalibration(path); });
}
