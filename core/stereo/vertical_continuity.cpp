// Stage 8 of the ISCC 2019 segmentation: below the border row gamma H, keep
// only what hangs from the trunk above it (the grass below is cut off).
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

const ParamBindings<ContinuityParams>& ContinuityParams::bindings() {
  const ContinuityParams d;
  static const auto b = ParamBindings<ContinuityParams>()
      .add(&ContinuityParams::gamma,
           ParamSpec::real("vertical_gamma", "Border row (gamma)", d.gamma, 0, 1, 0.05, "x H",
                           "Sec. III: below row gamma H only points vertically connected to the border row stay. "
                           "The paper used 0.2 or 0.4 without saying where; it must lie above the horizon."))
      .add(&ContinuityParams::opening,
           ParamSpec::integer("vertical_opening", "Opening element", d.opening, 0, 51, "px",
                              "Size of the elliptic opening applied below the border row before the continuity test "
                              "(not given in the paper; 0: none)."))
      .add(&ContinuityParams::mode,
           ParamSpec::choice("vertical_mode", "Continuity", {"column", "components"}, 0,
                             "column (default): a pixel stays when the column above it is foreground up to the border "
                             "row. components: 8-connected regions touching the border row stay (grass blobs joined "
                             "to the trunk's base stay too: TNR falls to ~0.77)."));
  return b;
}
const ParamSpecList& ContinuityParams::specs() { return bindings().specs(); }

cv::Mat verticalContinuity(const cv::Mat& mask, const ContinuityParams& p) {
  CV_Assert(mask.type() == CV_8UC1);
  const int border = std::clamp(static_cast<int>(std::lround(p.gamma * mask.rows)), 0, mask.rows);
  cv::Mat out = mask.clone();
  if (border >= mask.rows) return out;
  cv::Mat lower = mask.rowRange(border, mask.rows).clone();
  if (p.opening > 1) {
    const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.opening, p.opening});
    cv::morphologyEx(lower, lower, cv::MORPH_OPEN, element, {-1, -1}, 1, cv::BORDER_REPLICATE);
  }
  // Seeds: the row above the border (with gamma = 0 there is none, and the
  // top row of the lower part seeds itself).
  std::vector<std::uint8_t> seed(mask.cols, 255);
  if (border > 0)
    for (int x = 0; x < mask.cols; ++x) seed[x] = mask.at<std::uint8_t>(border - 1, x);
  cv::Mat kept = cv::Mat::zeros(lower.size(), CV_8U);
  if (p.mode == ContinuityParams::Mode::Column) {
    for (int x = 0; x < lower.cols; ++x) {
      if (!seed[x]) continue;
      for (int y = 0; y < lower.rows && lower.at<std::uint8_t>(y, x); ++y) kept.at<std::uint8_t>(y, x) = 255;
    }
  } else {
    cv::Mat labels;
    cv::connectedComponents(lower, labels, 8, CV_32S);
    std::vector<bool> touching(lower.rows * lower.cols + 1, false);
    for (int x = 0; x < lower.cols; ++x)
      if (seed[x] && lower.at<std::uint8_t>(0, x)) touching[labels.at<int>(0, x)] = true;
    for (int y = 0; y < lower.rows; ++y)
      for (int x = 0; x < lower.cols; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && touching[l]) kept.at<std::uint8_t>(y, x) = 255;
      }
  }
  kept.copyTo(out.rowRange(border, mask.rows));
  return out;
}

}  // namespace orchard::stereo
