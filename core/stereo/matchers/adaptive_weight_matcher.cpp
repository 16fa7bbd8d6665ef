// BL and BL-noSpatial: adaptive support weights (Yoon & Kweon, "Adaptive
// support-weight approach for correspondence search", TPAMI 2006), as the
// paper's ref. [21] (Hosni, Bleyer & Gelautz's evaluation of ASW variants)
// names them.
//  * Weight of a window pixel q for the centre p, in each image:
//    w(p, q) = exp(-(dc(p, q) / gamma_c + dg(p, q) / gamma_p)), dc the
//    Euclidean distance in CIELab, dg the Euclidean distance in the image.
//    Both images' weights multiply (the target's at p - d, q - d).
//  * Cost: truncated absolute difference summed over B, G, R, T = 40.
//  * Y&K's values: gamma_c = 5 (default 20 here, see specs()), gamma_p = 17.5, 35 x 35 window. WTA, no
//    post-processing (as Y&K's published maps).
//  * BL-noSpatial drops dg / gamma_p: the window is weighted by colour only.
// Deviation: the raw cost is truncated (Hosni et al.'s reading; Y&K used the
// plain AD). Exact weights, no quantised look-up tables.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/support_weights.h"

namespace orchard::stereo::detail {
namespace {

cv::Mat labOf(const cv::Mat& bgr8) {
  cv::Mat f, lab;
  bgr8.convertTo(f, CV_32F, 1.0 / 255.0);
  cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);  // L in [0, 100], a and b about [-127, 127]
  return lab;
}

class LabWeights : public SupportWeights {
 public:
  LabWeights(const MatchInput& in, int radius, double gammaC, double gammaP, int maxDisparity)
      : r_(radius), left_(maxDisparity + radius), gammaC_(gammaC), gammaP_(gammaP) {
    // Outside the reference, a colour no pixel has: its weight is exactly 0.
    cv::copyMakeBorder(labOf(in.reference), ref_, r_, r_, r_, r_, cv::BORDER_CONSTANT, cv::Scalar::all(1e4));
    // Left of the target, the edge colour (the cost replicates there too).
    cv::copyMakeBorder(labOf(in.target), tgt_, r_, r_, left_, r_, cv::BORDER_REPLICATE);
  }
  void reference(int dy, int dx, const cv::Rect& px, cv::Mat& out) const override {
    weights(ref_, px.x + r_, px.y + r_, dy, dx, px.size(), out);
  }
  bool usesTarget() const override { return true; }
  void target(int dy, int dx, const cv::Rect& px, cv::Mat& out) const override {
    weights(tgt_, px.x + left_, px.y + r_, dy, dx, px.size(), out);
  }

 private:
  // exp(-|Lab(p) - Lab(p + o)| / gamma_c - |o| / gamma_p) for p in the block
  // at (x, y) of the padded image; cv::sqrt and cv::exp are vectorised.
  void weights(const cv::Mat& lab, int x, int y, int dy, int dx, cv::Size size, cv::Mat& out) const {
    cv::Mat& dist = scratch();
    dist.create(size, CV_32F);
    for (int row = 0; row < size.height; ++row) {
      const float* p = lab.ptr<float>(y + row) + 3 * x;
      const float* q = lab.ptr<float>(y + row + dy) + 3 * (x + dx);
      float* o = dist.ptr<float>(row);
      for (int i = 0; i < size.width; ++i) {
        const float a = p[3 * i] - q[3 * i], b = p[3 * i + 1] - q[3 * i + 1], c = p[3 * i + 2] - q[3 * i + 2];
        o[i] = a * a + b * b + c * c;
      }
    }
    cv::sqrt(dist, dist);
    const double spatial = gammaP_ > 0 ? std::hypot(dx, dy) / gammaP_ : 0.0;
    dist.convertTo(dist, CV_32F, -1.0 / gammaC_, -spatial);
    cv::exp(dist, out);
  }
  // One scratch image per thread: strips run in parallel.
  static cv::Mat& scratch() {
    thread_local cv::Mat m;
    return m;
  }

  int r_, left_;
  double gammaC_, gammaP_;
  cv::Mat ref_, tgt_;
};

struct Keys {
  std::string window, gammaC, gammaP, truncation;
  explicit Keys(const std::string& prefix)
      : window(prefix + "window"), gammaC(prefix + "gamma_c"), gammaP(prefix + "gamma_p"),
        truncation(prefix + "truncation") {}
};

ParamSpecList specs(const Keys& k, bool spatial) {
  ParamSpec window = ParamSpec::integer(
      k.window, "Window size", 35, 3, 71, "px",
      "Side of the support window (odd). Yoon & Kweon: 35. The work grows with its square: smaller windows "
      "are much faster on large masks.");
  window.step = 2;
  ParamSpecList s = {
      window,
      // 20, not Y&K's quoted 5: the scale of their colour distance is not
      // stated, and in standard CIELab 5 keeps only near-identical colours
      // (cones nonocc 17.8 % bad pixels); 20 gives 4.2 %, close to their
      // published 3.97 %. 5 stays one setting away.
      ParamSpec::real(k.gammaC, "gamma_c - colour scale", 20, 0.1, 100, 0.5, "CIELab units",
                      "Colour distance (standard CIELab) at which a window pixel's weight falls by e. Yoon & "
                      "Kweon quote 5 in an unstated colour scale; 20 reproduces their cones result here."),
  };
  if (spatial)
    s.push_back(ParamSpec::real(k.gammaP, "gamma_p - distance scale", 17.5, 0.5, 1000, 0.5, "px",
                                "Image distance at which a window pixel's weight falls by e (per image). "
                                "Yoon & Kweon: 17.5 (half the window)."));
  s.push_back(ParamSpec::real(k.truncation, "T - cost truncation", 40, 1, 765, 1, "grey levels",
                              "Truncation of the absolute difference summed over B, G, R. 40 as in the "
                              "ASW evaluations of Hosni et al."));
  return s;
}

MatcherInfo info(const std::string& id, bool spatial) {
  MatcherInfo m;
  m.id = id;
  m.label = spatial ? "BL: adaptive support weights (colour + distance, both images)"
                    : "BL-noSpatial: adaptive support weights, colour only (both images)";
  m.source = "Yoon & Kweon, Adaptive support-weight approach for correspondence search, TPAMI 2006"
             + std::string(spatial ? "" : "; without the proximity term (Hosni et al., CVIU 2013)");
  m.inPaper = true;
  const Keys keys(keyPrefix(id));
  m.params = specs(keys, spatial);
  m.leftReference = [keys, spatial](const MatchInput& in, const ParamSet& p) {
    SupportJob job;
    job.radius = oddWindow(p, keys.window) / 2;
    job.truncation = static_cast<float>(p.real(keys.truncation));
    const double gammaP = spatial ? p.real(keys.gammaP) : 0.0;
    const LabWeights w(in, job.radius, p.real(keys.gammaC), gammaP, in.minDisparity + in.numDisparities);
    return supportWeightMatch(in, w, job);
  };
  return m;
}

}  // namespace

MatcherInfo adaptiveWeightMatcher() { return info("bl", true); }
MatcherInfo adaptiveWeightNoSpatialMatcher() { return info("bl-nospatial", false); }

}  // namespace orchard::stereo::detail
