#include "stereo/disparity_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framework/errors.h"

namespace orchard::stereo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(long long num, long long den) { return den > 0 ? static_cast<double>(num) / den : kNaN; }

void requireSameSize(const cv::Mat& a, const cv::Mat& b, const char* who, const char* what) {
  if (a.empty() || b.empty()) throw Error(std::string(who) + ": empty input");
  if (a.size() != b.size())
    throw Error(std::string(who) + ": " + what + " differ in size (" + std::to_string(a.cols) + "x" +
                std::to_string(a.rows) + " vs " + std::to_string(b.cols) + "x" + std::to_string(b.rows) + ")");
}

// A label map as 0/255 bytes. 8-bit input: non-zero in any channel is "in", so
// the segmented RGB image I_s can be passed as it is (the spec's mask =
// any(I_s != 0)). Other depths (disparity maps, for Table IV's D > 0): one
// channel, value > 0; NaN is not > 0, so a hole is "out".
cv::Mat labels(const cv::Mat& m, const char* who) {
  if (m.depth() == CV_8U) {
    std::vector<cv::Mat> channels;
    cv::split(m, channels);
    cv::Mat any = channels[0].clone();
    for (std::size_t i = 1; i < channels.size(); ++i) cv::max(any, channels[i], any);
    return any != 0;  // 0 / 255
  }
  if (m.channels() != 1) throw Error(std::string(who) + ": a non-8-bit map must have one channel");
  cv::Mat f;
  m.convertTo(f, CV_32F);
  return f > 0;
}

// A disparity map as CV_32F, one channel.
cv::Mat disparity32(const cv::Mat& m, const char* who) {
  if (m.channels() != 1) throw Error(std::string(who) + ": a disparity map must have one channel");
  cv::Mat f;
  m.convertTo(f, CV_32F);
  return f;
}

cv::Mat regionMask(const cv::Mat& region, const cv::Size& size, const char* who) {
  if (region.empty()) return cv::Mat(size, CV_8U, cv::Scalar(1));
  if (region.size() != size) throw Error(std::string(who) + ": the region differs in size from the maps");
  return labels(region, who);
}

bool valid(float v) { return std::isfinite(v); }
// Table III reads "no disparity" as 0: the paper's maps are 0 off the trunk.
float orZero(float v) { return std::isfinite(v) ? v : 0.0f; }

double median(std::vector<float>& v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  // Even count: the mean of the two middle values, as numpy.median.
  const double lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5 * (lower + upper);
}

// The shared loop of Middlebury's and KITTI's rates: pixels with finite
// T > 0 inside the region; a non-finite D is a hole, and holes are bad.
template <class IsBad>
BadPixels badOverTruth(const cv::Mat& disparity, const cv::Mat& truth, const cv::Mat& region,
                       const char* who, IsBad isBad) {
  requireSameSize(disparity, truth, who, "disparity and truth");
  const cv::Mat d = disparity32(disparity, who), t = disparity32(truth, who);
  const cv::Mat r = regionMask(region, t.size(), who);
  long long pixels = 0, bad = 0, dense = 0;
  for (int y = 0; y < t.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* tp = t.ptr<float>(y);
    const uchar* rp = r.ptr<uchar>(y);
    for (int x = 0; x < t.cols; ++x) {
      if (!rp[x] || !valid(tp[x]) || tp[x] <= 0) continue;
      ++pixels;
      if (!valid(dp[x])) {
        ++bad;
        continue;
      }
      ++dense;
      if (isBad(std::fabs(dp[x] - tp[x]), tp[x])) ++bad;
    }
  }
  BadPixels out;
  out.pixels = pixels;
  out.percent = pixels > 0 ? 100.0 * bad / pixels : kNaN;
  out.density = ratio(dense, pixels);
  return out;
}

}  // namespace

double MaskConfusion::tpr() const { return ratio(tp, tp + fn); }
double MaskConfusion::tnr() const { return ratio(tn, tn + fp); }
double MaskConfusion::acc() const { return ratio(tp + tn, tp + fp + tn + fn); }
double MaskConfusion::precision() const { return ratio(tp, tp + fp); }
double MaskConfusion::npv() const { return ratio(tn, tn + fn); }
double MaskConfusion::fpr() const { return ratio(fp, fp + tn); }
double MaskConfusion::fnr() const { return ratio(fn, fn + tp); }

MaskConfusion maskConfusion(const cv::Mat& predicted, const cv::Mat& truth) {
  requireSameSize(predicted, truth, "mask confusion", "masks");
  const cv::Mat p = labels(predicted, "mask confusion"), t = labels(truth, "mask confusion");
  MaskConfusion c;
  c.tp = cv::countNonZero(p & t);
  const long long positives = cv::countNonZero(t), predictedPositives = cv::countNonZero(p);
  c.fn = positives - c.tp;
  c.fp = predictedPositives - c.tp;
  c.tn = static_cast<long long>(t.total()) - c.tp - c.fn - c.fp;
  return c;
}

Overlap labelOverlap(const cv::Mat& predictedMask, const cv::Mat& truthMask) {
  // o(A, B) = n(A & B)^2 / (n(A) n(B)); NaN when A or B is empty.
  const MaskConfusion c = maskConfusion(predictedMask, truthMask);
  const auto o = [](long long both, long long na, long long nb) {
    return na > 0 && nb > 0 ? static_cast<double>(both) * both / (static_cast<double>(na) * nb) : kNaN;
  };
  Overlap out;
  out.tree = o(c.tp, c.tp + c.fp, c.tp + c.fn);     // = TPR * precision
  out.nonTree = o(c.tn, c.tn + c.fn, c.tn + c.fp);  // = TNR * NPV
  const long long n = c.tp + c.fp + c.tn + c.fn;
  out.all = o(c.tp + c.tn, n, n);                   // = ACC^2
  return out;
}

double badPixelPercentAll(const cv::Mat& disparity, const cv::Mat& truth, double delta) {
  requireSameSize(disparity, truth, "bad pixels", "disparity and truth");
  const cv::Mat d = disparity32(disparity, "bad pixels"), t = disparity32(truth, "bad pixels");
  long long bad = 0;
  for (int y = 0; y < t.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* tp = t.ptr<float>(y);
    for (int x = 0; x < t.cols; ++x)
      if (std::fabs(orZero(dp[x]) - orZero(tp[x])) > delta) ++bad;
  }
  // Eq. 12: N is every pixel, so the background counts as correct where both are 0.
  return 100.0 * bad / static_cast<double>(t.total());
}

double badPixelPercentOnTruth(const cv::Mat& disparity, const cv::Mat& truth, double delta) {
  requireSameSize(disparity, truth, "bad pixels on truth", "disparity and truth");
  const cv::Mat d = disparity32(disparity, "bad pixels on truth"), t = disparity32(truth, "bad pixels on truth");
  long long pixels = 0, bad = 0;
  for (int y = 0; y < t.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* tp = t.ptr<float>(y);
    for (int x = 0; x < t.cols; ++x) {
      if (!valid(tp[x]) || tp[x] <= 0) continue;
      ++pixels;
      // As in Table III, a missing D reads as 0 (and so is bad on the trunk).
      if (std::fabs(orZero(dp[x]) - tp[x]) > delta) ++bad;
    }
  }
  return pixels > 0 ? 100.0 * bad / pixels : kNaN;
}

double medianDisparityError(const cv::Mat& disparity, const cv::Mat& truth) {
  requireSameSize(disparity, truth, "median disparity error", "disparity and truth");
  const cv::Mat d = disparity32(disparity, "median disparity error");
  const cv::Mat t = disparity32(truth, "median disparity error");
  std::vector<float> dv, tv;
  for (int y = 0; y < t.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* tp = t.ptr<float>(y);
    for (int x = 0; x < t.cols; ++x) {
      if (!valid(tp[x]) || tp[x] <= 0) continue;
      tv.push_back(tp[x]);
      // D "valid" = finite and > 0: the paper's maps (and OpenCV matchers
      // after invalidation) write 0 where they give no disparity.
      if (valid(dp[x]) && dp[x] > 0) dv.push_back(dp[x]);
    }
  }
  return median(dv) - median(tv);  // NaN when either is empty
}

BadPixels middleburyBadPixels(const cv::Mat& disparity, const cv::Mat& truth, double delta,
                              const cv::Mat& region) {
  return badOverTruth(disparity, truth, region, "Middlebury bad pixels",
                      [delta](float err, float) { return err > delta; });
}

BadPixels kittiD1(const cv::Mat& disparity, const cv::Mat& truth, const cv::Mat& region) {
  // KITTI 2015 devkit: an outlier is off by more than 3 px AND by more than
  // 5 % of the true disparity.
  return badOverTruth(disparity, truth, region, "KITTI D1",
                      [](float err, float t) { return err > 3.0f && err > 0.05f * t; });
}

}  // namespace orchard::stereo
