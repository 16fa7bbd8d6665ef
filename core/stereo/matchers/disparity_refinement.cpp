#include "stereo/matchers/disparity_refinement.h"
#include "framework/parallel_for.h"

#include <cmath>
#include <limits>
#include <vector>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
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
  const cv::Rect holeBox = cv::boundingRect(holes);
  if (holeBox.empty()) return;
  // The medians read the filled map, not each other: each pixel's bin
  // (rounded disparity - first; -1 without one), over the holes' windows.
  const cv::Rect area = grow(holeBox, radius, disparity.size());
  const cv::Mat source = disparity(area);
  double lo = 0, hi = 0;
  cv::minMaxIdx(source, &lo, &hi, nullptr, nullptr, source == source);
  const int first = static_cast<int>(std::floor(lo)), bins = static_cast<int>(std::ceil(hi)) - first + 1;
  cv::Mat bin(area.size(), CV_16S);
  for (int y = 0; y < area.height; ++y) {
    const float* d = source.ptr<float>(y);
    short* o = bin.ptr<short>(y);
    for (int x = 0; x < area.width; ++x)
      o[x] = std::isfinite(d[x]) ? static_cast<short>(std::lround(d[x]) - first) : short(-1);
  }
  // A window whose pixels all have one disparity has it as its median,
  // whatever the weights: the least and greatest bin of each window tell
  // (trunks are nearly fronto-parallel, so most windows are such).
  cv::Mat low, high;
  {
    cv::Mat lowInput = bin.clone();
    lowInput.setTo(std::numeric_limits<short>::max(), bin < 0);
    const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1));
    cv::erode(lowInput, low, window);
    cv::dilate(bin, high, window);  // -1 (none) is below every bin
  }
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
  // Rows in parallel: each pixel writes only itself and reads `bin`. Four
  // interleaved histograms (by the neighbour's column mod 4): neighbours
  // mostly share a disparity, and one histogram would make every addition
  // wait for the previous one to the same bin.
  constexpr int kLanes = 4;
  cv::Mat result = disparity;
  parallelFor(cv::Range(holeBox.y, holeBox.y + holeBox.height), [&](const cv::Range& rows) {
    std::vector<float> histogram(static_cast<std::size_t>(std::max(bins, 1)) * kLanes);
    for (int y = rows.start; y < rows.end; ++y) {
      const uchar* isHole = holes.ptr<uchar>(y);
      const short* own = bin.ptr<short>(y - area.y) - area.x;
      for (int x = holeBox.x; x < holeBox.x + holeBox.width; ++x) {
        if (!isHole[x] || own[x] < 0) continue;
        const short lowest = low.at<short>(y - area.y, x - area.x);
        if (lowest == high.at<short>(y - area.y, x - area.x)) {
          result.at<float>(y, x) = static_cast<float>(first + lowest);
          continue;
        }
        // Only the window's own bins, [lowest, highest].
        const int span = high.at<short>(y - area.y, x - area.x) - lowest + 1;
        std::fill(histogram.begin(), histogram.begin() + span * kLanes, 0.f);
        float* h = histogram.data();
        const cv::Vec3b c = guide.at<cv::Vec3b>(y, x);
        const int u0 = std::max(area.x, x - radius), u1 = std::min(area.x + area.width - 1, x + radius);
        for (int v = std::max(area.y, y - radius); v <= std::min(area.y + area.height - 1, y + radius); ++v) {
          const short* b = bin.ptr<short>(v - area.y) - area.x;
          const uchar* g = guide.ptr<uchar>(v);
          const float* w = spatial.data() + (v - y + radius) * side + radius - x;
          for (int u = u0; u <= u1; ++u) {
            if (b[u] < 0) continue;
            const int db = g[3 * u] - c[0], dg = g[3 * u + 1] - c[1], dr = g[3 * u + 2] - c[2];
            const int dist = db * db + dg * dg + dr * dr;
            if (dist >= colourEnd) continue;
            h[(b[u] - lowest) * kLanes + (u & (kLanes - 1))] += colour[static_cast<std::size_t>(dist)] * w[u];
          }
        }
        float* sums = histogram.data();
        for (int k = 0; k < span; ++k) {
          const float* lanes = sums + k * kLanes;
          sums[k] = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);  // k <= k * kLanes: in place
        }
        float total = 0;
        for (int k = 0; k < span; ++k) total += sums[k];
        float cumulative = 0;
        for (int k = 0; k < span; ++k) {
          cumulative += sums[k];
          if (cumulative >= total / 2) {
            result.at<float>(y, x) = static_cast<float>(first + lowest + k);
            break;
          }
        }
      }
    }
  });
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
