#include "apples/apple_overlay.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace orchard::apples {

cv::Mat frameColorImage(const AppleFrame& f) {
  if (f.rgbd && !f.rgbd->color.empty()) return f.rgbd->color.clone();
  if (!f.cloud || !f.cloud->isOrganized() || !f.cloud->hasColor()) return {};
  const PointCloud& c = *f.cloud;
  cv::Mat img(static_cast<int>(c.height), static_cast<int>(c.width), CV_8UC3);
  for (std::size_t i = 0; i < c.size() && i < c.rgb.size(); ++i) {
    const std::uint32_t rgb = c.rgb[i];
    img.at<cv::Vec3b>(static_cast<int>(i / c.width), static_cast<int>(i % c.width)) =
        cv::Vec3b(rgb & 0xFF, (rgb >> 8) & 0xFF, (rgb >> 16) & 0xFF);
  }
  return img;
}

cv::Mat drawAppleOverlay(const AppleFrame& f, const AppleTruthList* truth, const AppleEvaluation* eval) {
  cv::Mat img = frameColorImage(f);
  if (img.empty()) return img;
  const int w = img.cols;
  const auto n = static_cast<std::uint32_t>(img.total());
  // Tint P_r so the colour filter's result shows without hiding the fruit.
  for (std::uint32_t i : f.colorKept) {
    if (i >= n) continue;
    cv::Vec3b& p = img.at<cv::Vec3b>(static_cast<int>(i / static_cast<std::uint32_t>(w)), static_cast<int>(i % static_cast<std::uint32_t>(w)));
    p = cv::Vec3b(p[0] / 2, p[1] / 2, static_cast<std::uint8_t>(128 + p[2] / 2));
  }
  const int thick = std::max(1, img.cols / 640);
  for (const auto& c : f.circles)
    if (c.inImage) cv::circle(img, {static_cast<int>(std::lround(c.u)), static_cast<int>(std::lround(c.v))},
                              static_cast<int>(std::lround(c.radius)), {0, 255, 255}, thick, cv::LINE_AA);
  // Stage 7's outline circles (cyan) where they gave the diameter.
  for (const auto& a : f.apples)
    if (a.silhouette.valid && !a.silhouette.sphereKept)
      cv::circle(img, {static_cast<int>(std::lround(a.silhouette.u)), static_cast<int>(std::lround(a.silhouette.v))},
                 static_cast<int>(std::lround(a.silhouette.radius)), {255, 255, 0}, thick, cv::LINE_AA);
  if (truth) {
    std::vector<bool> matched(truth->size(), false);
    if (eval)
      for (const auto& m : eval->matches)
        if (m.truth >= 0 && static_cast<std::size_t>(m.truth) < matched.size()) matched[static_cast<std::size_t>(m.truth)] = true;
    for (std::size_t t = 0; t < truth->size(); ++t) {
      const auto& a = (*truth)[t];
      if (!a.box) continue;
      // Reference balls are not scored: grey. Matched blue, missed red.
      const cv::Scalar colour = a.kind == "ball" ? cv::Scalar(160, 160, 160)
                                : !eval || matched[t] ? cv::Scalar(255, 64, 0) : cv::Scalar(0, 0, 255);
      cv::rectangle(img, cv::Point(static_cast<int>(a.box->u0), static_cast<int>(a.box->v0)),
                    cv::Point(static_cast<int>(a.box->u1), static_cast<int>(a.box->v1)), colour, thick);
    }
  }
  const CameraIntrinsics* k = f.intrinsics ? &*f.intrinsics : nullptr;
  for (std::size_t i = 0; i < f.apples.size(); ++i) {
    const auto& a = f.apples[i];
    if (!std::isfinite(a.u) || !std::isfinite(a.v)) continue;
    const cv::Point centre(static_cast<int>(std::lround(a.u)), static_cast<int>(std::lround(a.v)));
    const double r = k && a.centre.z() > 0 ? 0.5 * (k->fx + k->fy) * 0.5 * a.diameter / a.centre.z() : 10;
    cv::circle(img, centre, static_cast<int>(std::lround(r)), {0, 255, 0}, thick, cv::LINE_AA);
    cv::drawMarker(img, centre, {0, 255, 0}, cv::MARKER_CROSS, 6 * thick, thick);
    cv::putText(img, std::to_string(i), centre + cv::Point(static_cast<int>(r), 0), cv::FONT_HERSHEY_SIMPLEX,
                0.4 * thick, {0, 255, 0}, thick);
  }
  return img;
}

}  // namespace orchard::apples
