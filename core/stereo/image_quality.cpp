#include "stereo/image_quality.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "framework/errors.h"

namespace orchard::stereo {

namespace {

// Grey as the paper's tools see it: BT.601 rounded to 8 bits first (what
// cv::cvtColor and PIL's convert("L") both do), then double for the sums.
// An alpha channel (i1/i2 _r cut-outs are RGBA) is ignored, like PIL does.
cv::Mat grey64(const cv::Mat& image, const char* who) {
  if (image.empty()) throw Error(std::string(who) + ": empty image");
  if (image.depth() != CV_8U) throw Error(std::string(who) + ": expected an 8-bit image");
  cv::Mat grey;
  switch (image.channels()) {
    case 1: grey = image; break;
    case 3: cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY); break;
    default: throw Error(std::string(who) + ": expected 1, 3 or 4 channels");
  }
  cv::Mat out;
  grey.convertTo(out, CV_64F);
  return out;
}

void requireSameSize(const cv::Mat& a, const cv::Mat& b, const char* who) {
  if (a.size() != b.size())
    throw Error(std::string(who) + ": images differ in size (" + std::to_string(a.cols) + "x" +
                std::to_string(a.rows) + " vs " + std::to_string(b.cols) + "x" + std::to_string(b.rows) + ")");
}

// scipy.signal.ricker(points, a): the Mexican hat sampled at
// k - (points - 1) / 2, k = 0..points-1, so it is centred between two samples
// when points is even (always, for 10 * width). Kept as is: pyssim's numbers
// depend on it.
cv::Mat ricker(int points, double a) {
  cv::Mat w(1, points, CV_64F);
  const double amp = 2.0 / (std::sqrt(3.0 * a) * std::pow(CV_PI, 0.25));
  for (int k = 0; k < points; ++k) {
    const double x = k - (points - 1) / 2.0;
    const double xsq = x * x, wsq = a * a;
    w.at<double>(0, k) = amp * (1.0 - xsq / wsq) * std::exp(-xsq / (2.0 * wsq));
  }
  return w;
}

// One row of scipy.signal.cwt: convolve(signal, ricker(N, width), "same")
// with N = min(10 width, length) and zeros outside the signal. "same" keeps
// the full convolution from index (N - 1) / 2 (integer division); for a
// symmetric kernel that is a correlation anchored at N - 1 - (N - 1) / 2.
// filter2D switches to a tiled DFT once the kernel has 50 taps (double), so
// this stays fast; a hand-rolled FFT of both images at once measured slower.
cv::Mat cwtRow(const cv::Mat& signal, int width) {
  const int n = std::min(10 * width, signal.cols);
  cv::Mat kernel = ricker(n, width);
  cv::flip(kernel, kernel, 1);  // convolution, not correlation (a no-op for the symmetric kernel)
  cv::Mat out;
  cv::filter2D(signal, out, CV_64F, kernel, cv::Point(n - 1 - (n - 1) / 2, 0), 0, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace

double ssim(const cv::Mat& a, const cv::Mat& b) {
  requireSameSize(a, b, "ssim");
  const cv::Mat x = grey64(a, "ssim"), y = grey64(b, "ssim");
  constexpr int kWin = 11;
  if (x.rows < kWin || x.cols < kWin) throw Error("ssim: images are smaller than the 11x11 window");
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  const auto blur = [](const cv::Mat& m) {
    cv::Mat out;
    cv::GaussianBlur(m, out, cv::Size(kWin, kWin), 1.5, 1.5, cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat mx = blur(x), my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx);
  const cv::Mat syy = blur(y.mul(y)) - my.mul(my);
  const cv::Mat sxy = blur(x.mul(y)) - mx.mul(my);
  const cv::Mat num = (2 * mx.mul(my) + c1).mul(2 * sxy + c2);
  const cv::Mat den = (mx.mul(mx) + my.mul(my) + c1).mul(sxx + syy + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  // "Valid": only the centres whose 11x11 window lies inside the image, so
  // the border mode above never enters the result.
  const int r = kWin / 2;
  return cv::mean(map(cv::Rect(r, r, x.cols - 2 * r, x.rows - 2 * r)))[0];
}

double cwSsim(const cv::Mat& a, const cv::Mat& b, int widths) {
  requireSameSize(a, b, "cwSsim");
  if (widths < 1) throw Error("cwSsim: widths must be at least 1");
  // The grey image flattened row by row, as PIL's getdata() gives it: the
  // transform runs across row ends, exactly as in pyssim.
  const cv::Mat x = grey64(a, "cwSsim").reshape(1, 1), y = grey64(b, "cwSsim").reshape(1, 1);
  cv::Mat sumMag = cv::Mat::zeros(x.size(), CV_64F);  // sum_w |c1||c2| (= sum_w |c1 c2*|)
  cv::Mat sumSq = cv::Mat::zeros(x.size(), CV_64F);   // sum_w |c1|^2 + |c2|^2
  cv::Mat sumCross = cv::Mat::zeros(x.size(), CV_64F);  // sum_w c1 c2*
  for (int w = 1; w <= widths; ++w) {
    const cv::Mat c1 = cwtRow(x, w), c2 = cwtRow(y, w);
    const cv::Mat cross = c1.mul(c2);  // the Ricker wavelet is real: c2* = c2
    sumCross += cross;
    sumMag += cv::abs(cross);
    sumSq += c1.mul(c1) + c2.mul(c2);
  }
  // pyssim (SSIM.cw_ssim_value), per position, sums over the widths:
  //   [(2 sum|c1||c2| + K) / (sum|c1|^2 + sum|c2|^2 + K)]
  //     * [(2 |sum c1 c2*| + K) / (2 sum|c1 c2*| + K)],   K = 0.01,
  // then the plain average of that map over all positions.
  constexpr double k = 0.01;
  cv::Mat magnitude, phase;
  cv::divide(2 * sumMag + k, sumSq + k, magnitude);
  cv::divide(2 * cv::abs(sumCross) + k, 2 * sumMag + k, phase);
  return cv::mean(magnitude.mul(phase))[0];
}

double ncc(const cv::Mat& a, const cv::Mat& b, bool centred) {
  requireSameSize(a, b, "ncc");
  cv::Mat x = grey64(a, "ncc"), y = grey64(b, "ncc");
  if (centred) {
    x -= cv::mean(x)[0];
    y -= cv::mean(y)[0];
  }
  const double sxx = x.dot(x), syy = y.dot(y);
  // A constant-zero image (or, centred, any constant one) has no direction to
  // correlate with; 0 is the paper's "no match" end of its 0..1 range.
  if (sxx <= 0 || syy <= 0) return 0.0;
  return x.dot(y) / std::sqrt(sxx * syy);
}

double psnr(const cv::Mat& a, const cv::Mat& b) {
  requireSameSize(a, b, "psnr");
  const cv::Mat d = grey64(a, "psnr") - grey64(b, "psnr");
  const double mse = d.dot(d) / static_cast<double>(d.total());
  // MSE floored at 1: identical images give 10 log10(255^2) = 48.13 dB, the
  // paper's stated maximum, instead of infinity.
  return 10.0 * std::log10(255.0 * 255.0 / std::max(mse, 1.0));
}

}  // namespace orchard::stereo
