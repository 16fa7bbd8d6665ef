// Stages 1-4 of the ISCC 2019 segmentation: slices, contrast kernels, column
// curves, valleys and the greedy NMS across kernel sizes.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

const ParamBindings<ContrastBankParams>& ContrastBankParams::bindings() {
  const ContrastBankParams d;
  static const auto b = ParamBindings<ContrastBankParams>()
      .add(&ContrastBankParams::sliceHeight,
           ParamSpec::integer("slice_height", "Slice height", d.sliceHeight, 1, 4096, "rows",
                              "Sec. III: the image is cut into horizontal slices of 20 rows x the full width; the "
                              "last slice keeps what is left (8 rows at 288)."))
      .add(&ContrastBankParams::kernelScale,
           ParamSpec::real("kernel_scale", "Kernel size scale", d.kernelScale, 0, 10, 0.05, "x",
                           "The contrast kernels' sizes 8, 14, 22, 44, 64, 84 px (the paper's, for 384-px-wide "
                           "images) times this. 0: image width / 384, so other resolutions see the same trunks."))
      .add(&ContrastBankParams::envelope,
           ParamSpec::choice("kernel_envelope", "Kernel envelope", {"literal", "half", "full"}, 1,
                             "Gaussian envelope of Eq. 1's kernel: literal sigma^2 = s (as printed: big kernels "
                             "become plain blurs), half sigma = s/2 (default), full sigma = s."));
  return b;
}
const ParamSpecList& ContrastBankParams::specs() { return bindings().specs(); }

const ParamBindings<ValleyParams>& ValleyParams::bindings() {
  static const auto b = ParamBindings<ValleyParams>().add(
      &ValleyParams::alpha,
      ParamSpec::real("valley_alpha", "Valley threshold (alpha)", ValleyParams{}.alpha, 0.01, 1, 0.01, "",
                      "Sec. III: a valley is a run of columns where the curve, normalised to [0, 1] on its slice, "
                      "is below alpha; higher alpha accepts more and wider valleys (paper 0.4)."));
  return b;
}
const ParamSpecList& ValleyParams::specs() { return bindings().specs(); }

const ParamBindings<NmsParams>& NmsParams::bindings() {
  static const auto b = ParamBindings<NmsParams>().add(
      &NmsParams::iou, ParamSpec::real("nms_iou", "NMS overlap (IoU)", NmsParams{}.iou, 0, 1, 0.05, "",
                                       "GreedyNMS across kernel sizes: a box overlapping a better one of its slice by "
                                       "more than this is dropped. Not given in the paper (0.3 proposed; 0.5 raises "
                                       "TPR and lowers TNR)."));
  return b;
}
const ParamSpecList& NmsParams::specs() { return bindings().specs(); }

const std::vector<int>& paperKernelSizes() {
  static const std::vector<int> sizes{8, 14, 22, 44, 64, 84};
  return sizes;
}

// Eq. 1 read as a Gabor whose carrier runs along columns, f = 1 / (2 s):
// h(u) = exp(-u^2 / (2 sigma^2)) cos(pi u / s) for u in [-s, s]. Its central
// positive lobe (|u| < s/2) sits between negative ones, so a dark band about
// s wide on a brighter background gives a valley.
std::vector<float> contrastKernel(int s, ContrastBankParams::Envelope envelope) {
  s = std::max(s, 1);
  double sigma2 = s;  // literal: x'^2 / s_x
  if (envelope == ContrastBankParams::Envelope::Half) sigma2 = 0.25 * s * s;
  if (envelope == ContrastBankParams::Envelope::Full) sigma2 = static_cast<double>(s) * s;
  std::vector<double> h(2 * s + 1);
  for (int u = -s; u <= s; ++u) h[u + s] = std::exp(-0.5 * u * u / sigma2) * std::cos(M_PI * u / s);
  // Zero mean and unit L1 (not in the paper): a flat image then gives 0, and
  // the responses of different sizes are comparable in the NMS.
  const double mean = std::accumulate(h.begin(), h.end(), 0.0) / h.size();
  double l1 = 0;
  for (double& v : h) l1 += std::abs(v -= mean);
  std::vector<float> out(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) out[i] = static_cast<float>(l1 > 0 ? h[i] / l1 : 0);
  return out;
}

std::vector<Band> contrastCurves(const cv::Mat& grey, const ContrastBankParams& p, const CancelToken& cancel) {
  CV_Assert(grey.type() == CV_8UC1);
  const double scale = p.kernelScale > 0 ? p.kernelScale : grey.cols / 384.0;
  std::vector<int> sizes;
  for (int s : paperKernelSizes()) sizes.push_back(std::max(1, static_cast<int>(std::lround(s * scale))));
  std::vector<std::vector<float>> kernels;
  for (int s : sizes) kernels.push_back(contrastKernel(s, p.envelope));

  const int w = grey.cols, slice = std::max(1, p.sliceHeight);
  const int pad = sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end());
  std::vector<float> profile(w + 2 * pad);
  std::vector<Band> bands;
  for (int r0 = 0; r0 < grey.rows; r0 += slice) {
    cancel.check();
    Band band;
    band.row0 = r0;
    band.rows = std::min(slice, grey.rows - r0);
    band.sizes = sizes;
    // Column means of the slice, the sides replicated.
    std::fill(profile.begin(), profile.end(), 0.f);
    for (int r = r0; r < r0 + band.rows; ++r) {
      const std::uint8_t* row = grey.ptr<std::uint8_t>(r);
      for (int x = 0; x < w; ++x) profile[pad + x] += row[x];
    }
    for (int x = 0; x < w; ++x) profile[pad + x] /= static_cast<float>(band.rows);
    for (int i = 0; i < pad; ++i) {
      profile[i] = profile[pad];
      profile[pad + w + i] = profile[pad + w - 1];
    }
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      const std::vector<float>& h = kernels[k];
      const int s = sizes[k];
      std::vector<float> curve(w);
      for (int x = 0; x < w; ++x) {
        const float* p0 = &profile[pad + x - s];
        float acc = 0;
        for (std::size_t u = 0; u < h.size(); ++u) acc += h[u] * p0[u];
        curve[x] = acc;
      }
      band.curves.push_back(std::move(curve));
    }
    bands.push_back(std::move(band));
  }
  return bands;
}

std::vector<Box> valleyBoxes(const std::vector<Band>& bands, const ValleyParams& p) {
  std::vector<Box> out;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const Band& band = bands[b];
    for (std::size_t k = 0; k < band.curves.size(); ++k) {
      const std::vector<float>& c = band.curves[k];
      if (c.empty()) continue;
      const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
      const double range = *hi - *lo;
      if (!(range > 1e-6)) continue;  // a flat slice has no valley
      std::vector<float> sorted = c;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double median = sorted[sorted.size() / 2];
      const int w = static_cast<int>(c.size());
      for (int x = 0; x < w;) {
        if ((c[x] - *lo) / range >= p.alpha) {
          ++x;
          continue;
        }
        const int x0 = x;
        float runMin = c[x];
        while (x < w && (c[x] - *lo) / range < p.alpha) runMin = std::min(runMin, c[x++]);
        out.push_back({x0, x, band.row0, band.rows, band.sizes[k], median - runMin, static_cast<int>(b)});
      }
    }
  }
  return out;
}

std::vector<Box> suppressOverlaps(std::vector<Box> boxes, const NmsParams& p) {
  std::stable_sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.score > b.score; });
  std::vector<Box> kept;
  for (const Box& b : boxes) {
    bool suppressed = false;
    for (const Box& k : kept) {
      if (k.band != b.band) continue;
      const int inter = std::max(0, std::min(b.x1, k.x1) - std::max(b.x0, k.x0));
      const int uni = (b.x1 - b.x0) + (k.x1 - k.x0) - inter;
      if (uni > 0 && static_cast<double>(inter) / uni > p.iou) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept.push_back(b);
  }
  std::sort(kept.begin(), kept.end(), [](const Box& a, const Box& b) {
    return a.band != b.band ? a.band < b.band : a.x0 < b.x0;
  });
  return kept;
}

cv::Mat segmentedImage(const cv::Mat& bgr, const cv::Mat& mask) {
  cv::Mat out = cv::Mat::zeros(bgr.size(), bgr.type());
  bgr.copyTo(out, mask);
  return out;
}

}  // namespace orchard::stereo
