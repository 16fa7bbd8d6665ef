#include "stereo/matchers/disparity_refinement.h"

#include <cmath>
#include <limits>
#include <vector>
#include <opencv2/ximgproc.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {

cv::Mat leftRightCheck(cv::Mat& left, const cv::Mat& right, float tolerance) {
  CV_Assert(left.type() == CV_32F && right.type() == CV_32F && left.size() == right.size());
  cv::Mat rejected(left.size(), CV_8U, cv::Scalar(0));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < left.rows; ++y) {
    float* l = left.ptr<float>(y);
    const float* r = right.ptr<float>(y);
    uchar* out = rejected.ptr<uchar>(y);
    for (int x = 0; x < left.cols; ++x) {
      if (!std::isfinite(l[x])) continue;
      const int xr = x - static_cast<int>(std::lround(l[x]));
      const bool ok = xr >= 0 && xr < left.cols && std::isfinite(r[xr]) && std::abs(r[xr] - l[x]) <= tolerance;
      if (!ok) {
        l[x] = nan;
        out[x] = 255;
      }
    }
  }
  return rejected;
}

void fillFromBackground(cv::Mat& disparity, const cv::Mat& mask, const cv::Rect& box) {
  std::vector<float> fromLeft(static_cast<std::size_t>(box.width));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = box.y; y < box.y + box.height; ++y) {
    float* d = disparity.ptr<float>(y) + box.x;
    const uchar* m = mask.ptr<uchar>(y) + box.x;
    float last = nan;
    for (int x = 0; x < box.width; ++x) {
      if (std::isfinite(d[x])) last = d[x];
      fromLeft[static_cast<std::size_t>(x)] = last;
    }
    last = nan;
    for (int x = box.width - 1; x >= 0; --x) {
      if (std::isfinite(d[x])) {
        last = d[x];
        continue;
      }
      if (!m[x]) continue;
      const float a = fromLeft[static_cast<std::size_t>(x)];
      // std::fmin returns the number when the other side has none.
      d[x] = std::fmin(a, last);
    }
  }
}

namespace {

void bilateralMedian(cv::Mat& disparity, const cv::Mat& holes, const cv::Mat& guide, int radius,
                     double sigmaColour, double sigmaSpace) {
  const cv::Mat source = disparity.clone();  // medians read the filled map, not each other
  double lo = 0, hi = 0;
  cv::minMaxIdx(source, &lo, &hi, nullptr, nullptr, source == source);
  const int first = static_cast<int>(std::floor(lo)), bins = static_cast<int>(std::ceil(hi)) - first + 1;
  // Look-up tables: colour weight by squared 8-bit distance (0 beyond 16
  // sigma^2, where it is below 1e-7), spatial weight by offset.
  const int colourEnd = static_cast<int>(16 * sigmaColour * sigmaColour) + 1;
  std::vector<float> colour(static_cast<std::size_t>(colourEnd));
  for (int i = 0; i < colourEnd; ++i) colour[static_cast<std::size_t>(i)] = float(std::exp(-i / (sigmaColour * sigmaColour)));
  const int side = 2 * radius + 1;
  std::vector<float> spatial(static_cast<std::size_t>(side) * side);
  for (int v = -radius; v <= radius; ++v)
    for (int u = -radius; u <= radius; ++u)
      spatial[static_cast<std::size_t>((v + radius) * side + u + radius)] =
          float(std::exp(-(u * u + v * v) / (sigmaSpace * sigmaSpace)));
  std::vector<float> histogram(static_cast<std::size_t>(std::max(bins, 1)));
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      if (!holes.at<uchar>(y, x) || !std::isfinite(source.at<float>(y, x))) continue;
      std::fill(histogram.begin(), histogram.end(), 0.f);
      const cv::Vec3b c = guide.at<cv::Vec3b>(y, x);
      float total = 0;
      for (int v = std::max(0, y - radius); v <= std::min(disparity.rows - 1, y + radius); ++v) {
        const float* d = source.ptr<float>(v);
        const cv::Vec3b* g = guide.ptr<cv::Vec3b>(v);
        for (int u = std::max(0, x - radius); u <= std::min(disparity.cols - 1, x + radius); ++u) {
          if (!std::isfinite(d[u])) continue;
          const int db = g[u][0] - c[0], dg = g[u][1] - c[1], dr = g[u][2] - c[2];
          const int dist = db * db + dg * dg + dr * dr;
          if (dist >= colourEnd) continue;
          const float w = colour[static_cast<std::size_t>(dist)] *
                          spatial[static_cast<std::size_t>((v - y + radius) * side + u - x + radius)];
          histogram[static_cast<std::size_t>(std::lround(d[u]) - first)] += w;
          total += w;
        }
      }
      float cumulative = 0;
      for (int b = 0; b < bins; ++b) {
        cumulative += histogram[static_cast<std::size_t>(b)];
        if (cumulative >= total / 2) {
          disparity.at<float>(y, x) = static_cast<float>(first + b);
          break;
        }
      }
    }
}

void ximgprocMedian(cv::Mat& disparity, const cv::Mat& holes, const cv::Mat& guide, int radius, double sigma) {
  // Only the filled pixels change: filter around them, not the whole box.
  Region filled;
  filled.mask = holes;
  filled.box = cv::boundingRect(holes);
  for (const cv::Rect& holeBox : workBoxes(filled, radius)) {
    const cv::Rect area = grow(holeBox, radius, disparity.size());
    cv::Mat src = disparity(area).clone();
    const cv::Mat valid = src == src;  // NaN != NaN
    src.setTo(0, ~valid);
    // weightedMedianFilter's mask is 0/1: pixels without a disparity take no
    // part in any neighbourhood's histogram.
    cv::Mat use;
    valid.convertTo(use, CV_8U, 1.0 / 255.0);
    cv::Mat filtered;
    cv::ximgproc::weightedMedianFilter(guide(area), src, filtered, radius, sigma, cv::ximgproc::WMF_EXP, use);
    const cv::Mat replace = (holes(area) != 0) & valid;
    filtered.copyTo(disparity(area), replace);
  }
}

}  // namespace

void weightedMedianFill(cv::Mat& disparity, const cv::Mat& holes, const cv::Mat& mask,
                        const cv::Mat& guide, const cv::Rect& box, int radius, double sigmaColour,
                        double sigmaSpace, MedianWeights weights) {
  fillFromBackground(disparity, mask, box);
  if (radius <= 0 || cv::countNonZero(holes) == 0) return;
  if (weights == MedianWeights::kBilateral) bilateralMedian(disparity, holes, guide, radius, sigmaColour, sigmaSpace);
  else ximgprocMedian(disparity, holes, guide, radius, sigmaColour);
}

}  // namespace orchard::stereo::detail
