#include "trunks/trunk_overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/errors.h"

namespace orchard::trunks {
namespace {

cv::Vec3b bgr(Rgb c) { return {c.b, c.g, c.r}; }

cv::Vec3b colourOf(CoinEvent e) { return bgr(coinEventColour(e)); }
const cv::Vec3b kGreen = bgr(kAcceptedColour), kRed = bgr(kRejectedColour), kYellow = bgr(kCoarseCandidateColour);


void putPixel(cv::Mat& img, int row, int col, int scale, const cv::Vec3b& c) {
  cv::rectangle(img, cv::Rect(col * scale, row * scale, scale, scale), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
}

void drawRangeLines(cv::Mat& img, const PolarGeometry& g, int scale) {
  for (double r : {5.0, 10.0}) {
    const int row = g.rowOfRange(r);
    if (row >= 0 && row < g.rows) cv::line(img, {0, row * scale}, {img.cols - 1, row * scale}, cv::Scalar(0, 0, 255), 1);
  }
}

void drawCandidates(cv::Mat& img, const TrunkFrame& f, int kO, int scale) {
  const int half = kO / 2;
  for (const auto& d : f.selection.detections) {
    const cv::Vec3b c = d.accepted ? kGreen : kRed;
    cv::rectangle(img, cv::Rect((d.col - half) * scale, (d.row - half) * scale, kO * scale, kO * scale),
                  cv::Scalar(c[0], c[1], c[2]), std::max(1, scale / 2));
  }
}

void drawTruth(cv::Mat& img, const PolarGeometry& g, const FrameTruth& truth, int scale) {
  for (const auto& t : truth.trunks) {
    const double r = std::hypot(t.x, t.y), b = std::atan2(t.y, t.x) * 180 / M_PI;
    const int row = g.rowOfRange(r), col = g.colOfBearing(b);
    if (row < 0 || row >= g.rows || col < 0 || col >= g.cols) continue;
    const int radius = std::max(3, static_cast<int>(t.diameter / 2 / g.mu * scale));
    cv::circle(img, {col * scale + scale / 2, row * scale + scale / 2}, radius,
               t.visible ? cv::Scalar(255, 120, 0) : cv::Scalar(120, 40, 0), std::max(1, scale / 3));
  }
}

}  // namespace

cv::Mat drawPolarLevel(const TrunkFrame& f, int level, int scale, const FrameTruth* truth) {
  const PolarImage& im = f.polar.at(static_cast<std::size_t>(level));
  cv::Mat img(im.geometry.rows * scale, im.geometry.cols * scale, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int r = 0; r < im.geometry.rows; ++r)
    for (int c = 0; c < im.geometry.cols; ++c) {
      if (!im.occupied.at<std::uint8_t>(r, c)) continue;
      const bool measured = im.counts.at<std::uint16_t>(r, c) > 0;
      putPixel(img, r, c, scale, measured ? cv::Vec3b(170, 170, 170) : cv::Vec3b(110, 110, 110));
    }
  if (static_cast<std::size_t>(level) < f.concavity.size())
    for (const auto& coin : f.concavity[static_cast<std::size_t>(level)].coins)
      for (const auto& s : coin.steps) putPixel(img, s.row, s.col, scale, colourOf(s.event));
  drawRangeLines(img, im.geometry, scale);
  if (static_cast<std::size_t>(level) + 1 == f.polar.size()) {
    // Candidates of I_1 in yellow, converted to I_N.
    if (f.concavity.size() > 1) {
      const PolarGeometry& g1 = f.polar.front().geometry;
      const PolarGeometry& gn = im.geometry;
      for (const auto& s : f.concavity.front().finals) {
        const int r0 = gn.rowOfRange(g1.rangeNearEdge(s.row) + g1.mu - 1e-6), r1 = gn.rowOfRange(g1.rangeNearEdge(s.row) + 1e-6);
        const int c0 = gn.colOfBearing(g1.bearingMaxDeg - s.col * g1.thetaDeg - 1e-6);
        const int c1 = gn.colOfBearing(g1.bearingMaxDeg - (s.col + 1) * g1.thetaDeg + 1e-6);
        cv::rectangle(img, cv::Rect(c0 * scale, r0 * scale, (c1 - c0 + 1) * scale, (r1 - r0 + 1) * scale),
                      cv::Scalar(kYellow[0], kYellow[1], kYellow[2]), 1);
      }
    }
    drawCandidates(img, f, 11, scale);
  }
  if (truth) drawTruth(img, im.geometry, *truth, scale);
  return img;
}

cv::Mat drawDensityMap(const TrunkFrame& f, int kO, int scale) {
  const cv::Mat& d = f.selection.density;
  cv::Mat logd;
  cv::log(d + 1, logd);
  double mx = 1;
  cv::minMaxLoc(logd, nullptr, &mx);
  cv::Mat grey;
  logd.convertTo(grey, CV_8U, 255.0 / std::max(mx, 1e-6));
  cv::Mat img;
  cv::applyColorMap(grey, img, cv::COLORMAP_INFERNO);
  if (scale > 1) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  drawRangeLines(img, f.polar.back().geometry, scale);
  drawCandidates(img, f, kO, scale);
  return img;
}

void writeTrunkPictures(const TrunkFrame& f, const std::string& stem, const FrameTruth* truth, int kO) {
  for (std::size_t l = 0; l < f.polar.size(); ++l) {
    const int scale = l == 0 ? 8 : 2;
    const std::string path = stem + "_polar" + std::to_string(l + 1) + ".png";
    if (!cv::imwrite(path, drawPolarLevel(f, static_cast<int>(l), scale, truth))) throw IoError(path, "cannot write image");
  }
  const std::string path = stem + "_density.png";
  if (!cv::imwrite(path, drawDensityMap(f, kO, 2))) throw IoError(path, "cannot write image");
}

}  // namespace orchard::trunks
