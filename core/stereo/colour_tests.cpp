// Stages 5-7 of the ISCC 2019 segmentation: bright points per box (Eq. 3-4),
// the global MAD test (Eq. 5-8) and the sky "energy" test (Eq. 9-11). RGB and
// HSV are in [0, 1], as Eq. 11 compares H with S and V directly.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

const ParamBindings<BrightParams>& BrightParams::bindings() {
  static const auto b = ParamBindings<BrightParams>().add(
      &BrightParams::k, ParamSpec::real("bright_k", "Bright-point factor (k)", BrightParams{}.k, 0, 10, 0.1, "sigma",
                                        "Eq. 4: in each box, a pixel with V >= mean + k sigma (V = max(R, G, B)) is "
                                        "dropped as a bright point (paper 3)."));
  return b;
}
const ParamSpecList& BrightParams::specs() { return bindings().specs(); }

const ParamBindings<MadParams>& MadParams::bindings() {
  const MadParams d;
  static const auto b = ParamBindings<MadParams>()
      .add(&MadParams::lambda1, ParamSpec::real("mad_lambda1", "MAD factor on V (lambda1)", d.lambda1, 0, 20, 0.1, "x MAD",
                                                "Eq. 8: a pixel passes the brightness test when |V - mean V| < "
                                                "lambda1 x the mean absolute deviation (paper 5)."))
      .add(&MadParams::lambda2, ParamSpec::real("mad_lambda2", "MAD factor on U (lambda2)", d.lambda2, 0, 20, 0.1, "x MAD",
                                                "Eq. 8: the same on the greenness U = G max(G-R,0) max(G-B,0) (paper "
                                                "1.3)."))
      .add(&MadParams::combine, ParamSpec::choice("mad_combine", "MAD combination", {"or", "and"}, 1,
                                                  "Eq. 8 prints OR: with lambda1 = 5 nearly every pixel passes the V "
                                                  "test, so the stage does almost nothing. AND (default) keeps a pixel "
                                                  "only when both tests pass, which matches Table II's accuracy."));
  return b;
}
const ParamSpecList& MadParams::specs() { return bindings().specs(); }

const ParamBindings<SkyParams>& SkyParams::bindings() {
  static const auto b = ParamBindings<SkyParams>().add(
      &SkyParams::reading,
      ParamSpec::choice("sky_test", "Sky test (Eq. 11)", {"recheck", "literal", "t0-only", "off"}, 0,
                        "recheck (default): a blue-dominant pixel (W > 0, Eq. 9-10) is discarded only when it is "
                        "also bright (not H > S and H > V), as the text intends. literal: Eq. 11 as printed, "
                        "which also removes grey bark (TPR falls to ~0.44). t0-only: Eq. 10 alone. off: no test."));
  return b;
}
const ParamSpecList& SkyParams::specs() { return bindings().specs(); }

namespace {

struct Rgb {
  float r, g, b;
};
Rgb rgbAt(const cv::Vec3b& bgr) { return {bgr[2] / 255.f, bgr[1] / 255.f, bgr[0] / 255.f}; }
float valueOf(const Rgb& c) { return std::max({c.r, c.g, c.b}); }
float greenness(const Rgb& c) { return c.g * std::max(c.g - c.r, 0.f) * std::max(c.g - c.b, 0.f); }  // Eq. 7

// Hue / 360 and saturation in [0, 1], as MATLAB's rgb2hsv gives them.
void hueSaturation(const Rgb& c, float& h, float& s) {
  const float mx = std::max({c.r, c.g, c.b}), mn = std::min({c.r, c.g, c.b}), d = mx - mn;
  s = mx > 0 ? d / mx : 0;
  if (d <= 0) {
    h = 0;
    return;
  }
  float deg;
  if (mx == c.r) deg = 60 * std::fmod((c.g - c.b) / d + 6, 6.f);
  else if (mx == c.g) deg = 60 * ((c.b - c.r) / d + 2);
  else deg = 60 * ((c.r - c.g) / d + 4);
  h = deg / 360.f;
}

}  // namespace

BrightResult removeBrightPoints(const cv::Mat& bgr, const std::vector<Box>& boxes, const BrightParams& p) {
  BrightResult out{cv::Mat::zeros(bgr.size(), CV_8U), cv::Mat::zeros(bgr.size(), CV_8U)};
  for (const Box& box : boxes) {
    const cv::Rect r(box.x0, box.row0, box.x1 - box.x0, box.rows);
    double sum = 0, sum2 = 0;
    const double n = static_cast<double>(r.area());
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const double v = valueOf(rgbAt(bgr.at<cv::Vec3b>(y, x)));
        sum += v;
        sum2 += v * v;
      }
    const double mean = sum / n;
    const double sigma = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0;  // Eq. 3
    const double limit = mean + p.k * sigma;
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        // Eq. 4's strict "<": a flat box (sigma 0) loses all its pixels. In
        // real images only saturated sky is that flat, and dropping it is
        // right (keeping flat boxes lowers TNR on the ISCC set by 0.002).
        const bool keep = valueOf(rgbAt(bgr.at<cv::Vec3b>(y, x))) < limit;
        // A pixel kept by an overlapping box stays kept.
        if (keep) {
          out.kept.at<std::uint8_t>(y, x) = 255;
          out.removed.at<std::uint8_t>(y, x) = 0;
        } else if (!out.kept.at<std::uint8_t>(y, x)) {
          out.removed.at<std::uint8_t>(y, x) = 255;
        }
      }
  }
  return out;
}

cv::Mat madRejects(const cv::Mat& bgr, const cv::Mat& mask, const MadParams& p) {
  cv::Mat rejects = cv::Mat::zeros(bgr.size(), CV_8U);
  // Two passes over the mask's pixels, in row order: the means, then the
  // mean absolute deviations (Eq. 5-6) and the test.
  std::vector<float> v, u;
  v.reserve(static_cast<std::size_t>(cv::countNonZero(mask)));
  u.reserve(v.capacity());
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if (m[x]) {
        const Rgb c = rgbAt(row[x]);
        v.push_back(valueOf(c));
        u.push_back(greenness(c));
      }
  }
  if (v.empty()) return rejects;
  const auto meanOf = [](const std::vector<float>& a) {
    double s = 0;
    for (float x : a) s += x;
    return s / a.size();
  };
  const double vMean = meanOf(v), uMean = meanOf(u);
  double vMad = 0, uMad = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    vMad += std::abs(v[i] - vMean);
    uMad += std::abs(u[i] - uMean);
  }
  vMad /= v.size();
  uMad /= u.size();
  // A test whose deviation is 0 everywhere (no green at all: U = 0) rejects
  // nothing; the strict "<" of Eq. 8 would reject every pixel.
  const auto passes = [](double dev, double lambda, double mad) { return mad <= 0 || dev < lambda * mad; };
  std::size_t i = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    std::uint8_t* out = rejects.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if (m[x]) {
        const bool vOk = passes(std::abs(v[i] - vMean), p.lambda1, vMad);
        const bool uOk = passes(std::abs(u[i] - uMean), p.lambda2, uMad);
        ++i;
        const bool keep = p.combine == MadParams::Combine::Or ? (vOk || uOk) : (vOk && uOk);
        if (!keep) out[x] = 255;
      }
  }
  return rejects;
}

cv::Mat skyDiscard(const cv::Mat& bgr, const SkyParams& p) {
  cv::Mat out = cv::Mat::zeros(bgr.size(), CV_8U);
  if (p.reading == SkyParams::Reading::Off) return out;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const Rgb c = rgbAt(row[x]);
      // Eq. 9: positive only for blue-dominant pixels with B > G > R.
      const float w = c.b * std::max(c.b - c.r, 0.f) * std::max(c.b - c.g, 0.f) * std::max(c.g - c.r, 0.f);
      const bool t0 = !(w > 0);  // Eq. 10: 1 = not sky
      bool t = t0;
      // The re-check only matters where T0 = 0; the literal form everywhere.
      if (p.reading == SkyParams::Reading::Literal || (p.reading == SkyParams::Reading::ReCheck && !t0)) {
        float h, s;
        hueSaturation(c, h, s);
        const float v = valueOf(c);
        const bool hs = h > s, hv = h > v;
        t = p.reading == SkyParams::Reading::Literal ? ((t0 != hs) && (t0 != hv)) : (t0 || (hs && hv));
      }
      o[x] = t ? 0 : 255;
    }
  }
  return out;
}

}  // namespace orchard::stereo
