// Stereo calibration as text (KITTI calib P0..P3 / P_rect_0x, Middlebury calib.txt) through readStereoCalibration, both KITTI pairs.
#include "fuzz_common.h"
#include "stereo/stereo_calibration.h"

ORCHARD_FUZZ_MAX_LEN(16384);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "calib.txt");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::stereo::readStereoCalibration(path, "2-3"); orchard::stereo::readStereoCalibration(path, "0-1"); });
}
