// ROS 2 messages of a bag (CDR) through the decoders and the conversions a
// frame goes through (io/bag/bag_messages.h). The first byte chooses the
// type: 0 PointCloud2, 1 Image, 2 CompressedImage, 3 CameraInfo. A compressed
// image stops before cv::imdecode: OpenCV's codecs are not ours to fuzz here.
#include <vector>

#include "fuzz_common.h"
#include "io/bag/bag_messages.h"
#include "io/bag/cdr.h"

ORCHARD_FUZZ_MAX_LEN(65536);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::vector<std::uint8_t> bytes(data + 1, data + size);
  using namespace orchard::bag;
  const std::string where = "fuzz message";
  switch (data[0] % 4) {
    case 0:
      return orchard::fuzz::expectOnlyOrchardErrors([&] {
        PointCloud2Msg m;
        decodeCdr(bytes, m, where);
        toCloud(m, where);
      });
    case 1:
      orchard::fuzz::expectOnlyOrchardErrors([&] {
        ImageMsg m;
        decodeCdr(bytes, m, where);
        orchard::fuzz::expectOnlyOrchardErrors([&] { toColorImage(m, where); });
        toDepthImage(m, where);
      });
      return 0;
    case 2:
      return orchard::fuzz::expectOnlyOrchardErrors([&] {
        CompressedImageMsg m;
        decodeCdr(bytes, m, where);
      });
    default:
      return orchard::fuzz::expectOnlyOrchardErrors([&] {
        CameraInfoMsg m;
        decodeCdr(bytes, m, where);
        toIntrinsics(m, where);
      });
  }
}
