// The convex pipeline's exact labels: NAME.objects.json ([{"id", "kind", "shape"}])
// beside a fixed, valid 16-bit label image, through convex::loadObjectLabels.
#include <opencv2/imgcodecs.hpp>

#include "convex/convex_input.h"
#include "convex/fruit_scenes.h"
#include "fuzz_common.h"

ORCHARD_FUZZ_MAX_LEN(32768);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cv::Size kSize(8, 6);
  static const std::string labels = [] {
    const std::string p = orchard::fuzz::scratchDir() + "/scene.labels.png";
    cv::Mat ids(kSize, CV_16U, cv::Scalar(0));
    ids(cv::Rect(1, 1, 3, 3)).setTo(1);
    ids(cv::Rect(5, 2, 2, 3)).setTo(2);
    if (!cv::imwrite(p, ids)) std::abort();
    return p;
  }();
  const std::string objects = orchard::convex::objectsPathFor(labels);
  const std::string name = objects.substr(objects.find_last_of('/') + 1);
  orchard::fuzz::writeInput(data, size, name);
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::convex::loadObjectLabels(labels, kSize); });
}
