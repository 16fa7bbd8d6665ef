#include "stereo/matchers/guided_filter.h"

#include <algorithm>
#include <opencv2/core/hal/intrin.hpp>

#include "stereo/matchers/fast_filters.h"

namespace orchard::stereo::detail {

ColourGuidedFilter::ColourGuidedFilter(const cv::Mat& guide, int radius, double eps, cv::Rect out)
    : radius_(radius) {
  CV_Assert(guide.type() == CV_32FC3);
  const cv::Rect all(0, 0, guide.cols, guide.rows);
  out_ = out.empty() ? all : out & all;
  mid_ = cv::Rect(out_.x - radius, out_.y - radius, out_.width + 2 * radius, out_.height + 2 * radius) & all;
  int rows = guide.rows, cols = guide.cols;
  // Every per-pixel quantity is a 4-lane vector so the slice loops vectorise:
  // guide [1, B, G, R], its window mean [0, mB, mG, mR].
  guide_ = scratch(Scratch::kGuide, rows, cols, CV_32FC4);
  for (int y = 0; y < rows; ++y) {
    const float* g = guide.ptr<float>(y);
    float* o = guide_.ptr<float>(y);
    for (int x = 0; x < cols; ++x, g += 3, o += 4) o[0] = 1.f, o[1] = g[0], o[2] = g[1], o[3] = g[2];
  }
  meanI_ = scratch(Scratch::kGuideMean, mid_.height, mid_.width, CV_32FC4);
  boxMean(guide_, radius_, mid_, meanI_);
  // Second moments I_i I_j (6 of them), boxed at once.
  cv::Mat moments = scratch(Scratch::kGuideMoments, rows, cols, CV_32FC(6));
  cv::Mat meanMoments = scratch(Scratch::kGuideMomentMeans, mid_.height, mid_.width, CV_32FC(6));
  for (int y = 0; y < rows; ++y) {
    const float* g = guide.ptr<float>(y);
    float* m = moments.ptr<float>(y);
    for (int x = 0; x < cols; ++x, g += 3, m += 6) {
      m[0] = g[0] * g[0], m[1] = g[0] * g[1], m[2] = g[0] * g[2];
      m[3] = g[1] * g[1], m[4] = g[1] * g[2], m[5] = g[2] * g[2];
    }
  }
  boxMean(moments, radius_, mid_, meanMoments);
  // The inverse of cov(I) + eps U, its 6 distinct entries as two 4-channel
  // images: four pixels of each load as one vector per entry.
  rows = mid_.height, cols = mid_.width;
  inverseA_ = scratch(Scratch::kGuideInverseA, rows, cols, CV_32FC4);
  inverseB_ = scratch(Scratch::kGuideInverseB, rows, cols, CV_32FC4);
  for (int y = 0; y < rows; ++y) {
    float* mi = meanI_.ptr<float>(y);
    const float* mm = meanMoments.ptr<float>(y);
    float* ia = inverseA_.ptr<float>(y);
    float* ib = inverseB_.ptr<float>(y);
    for (int x = 0; x < cols; ++x, mi += 4, mm += 6, ia += 4, ib += 4) {
      mi[0] = 0.f;  // the mean of the constant 1 is not used
      // Covariance + eps on the diagonal, inverted by cofactors (in double:
      // flat patches make it nearly eps * U, and the cofactors cancel).
      const double a = mm[0] - double(mi[1]) * mi[1] + eps, b = mm[1] - double(mi[1]) * mi[2],
                   c = mm[2] - double(mi[1]) * mi[3], d = mm[3] - double(mi[2]) * mi[2] + eps,
                   e = mm[4] - double(mi[2]) * mi[3], f = mm[5] - double(mi[3]) * mi[3] + eps;
      const double A = d * f - e * e, B = c * e - b * f, C = b * e - c * d;
      const double D = a * f - c * c, E = b * c - a * e, F = a * d - b * b;
      const double det = a * A + b * B + c * C;
      const float i00 = float(A / det), i01 = float(B / det), i02 = float(C / det);
      const float i11 = float(D / det), i12 = float(E / det), i22 = float(F / det);
      ia[0] = i00, ia[1] = i01, ia[2] = i02, ia[3] = i11;
      ib[0] = i12, ib[1] = i22, ib[2] = ib[3] = 0.f;
    }
  }
}

void ColourGuidedFilter::filter(const cv::Mat& p, cv::Mat& q) {
  CV_Assert(p.type() == CV_32F && p.size() == guide_.size());
  means_ = scratch(Scratch::kMeans, mid_.height, mid_.width, CV_32FC4);
  coefficients_ = scratch(Scratch::kCoefficients, mid_.height, mid_.width, CV_32FC4);
  meanCoefficients_ = scratch(Scratch::kMeanCoefficients, out_.height, out_.width, CV_32FC4);
  // Window means of [p, p B, p G, p R].
  boxMeanOfProducts(p, guide_, radius_, mid_, means_);
  // cov(I, p)_c = mean(I_c p) - mean(I_c) mean(p); a = inverse * cov;
  // b = mean(p) - a . mean(I). Stored as [b, a_B, a_G, a_R]; four pixels
  // at a time, one vector per quantity.
  using cv::v_float32x4;
  for (int y = 0; y < mid_.height; ++y) {
    const float* m = means_.ptr<float>(y);
    const float* mi = meanI_.ptr<float>(y);
    const float* ia = inverseA_.ptr<float>(y);
    const float* ib = inverseB_.ptr<float>(y);
    float* c = coefficients_.ptr<float>(y);
    int x = 0;
    for (; x + 4 <= mid_.width; x += 4) {
      v_float32x4 mp, m0, m1, m2, z, i0, i1, i2, i00, i01, i02, i11, i12, i22, pad0, pad1;
      cv::v_load_deinterleave(m + 4 * x, mp, m0, m1, m2);
      cv::v_load_deinterleave(mi + 4 * x, z, i0, i1, i2);
      cv::v_load_deinterleave(ia + 4 * x, i00, i01, i02, i11);
      cv::v_load_deinterleave(ib + 4 * x, i12, i22, pad0, pad1);
      const v_float32x4 c0 = m0 - i0 * mp, c1 = m1 - i1 * mp, c2 = m2 - i2 * mp;
      const v_float32x4 a0 = i00 * c0 + i01 * c1 + i02 * c2;
      const v_float32x4 a1 = i01 * c0 + i11 * c1 + i12 * c2;
      const v_float32x4 a2 = i02 * c0 + i12 * c1 + i22 * c2;
      const v_float32x4 b = mp - a0 * i0 - a1 * i1 - a2 * i2;
      cv::v_store_interleave(c + 4 * x, b, a0, a1, a2);
    }
    for (; x < mid_.width; ++x) {
      const float* mx = m + 4 * x;
      const float* ix = mi + 4 * x;
      const float* va = ia + 4 * x;
      const float* vb = ib + 4 * x;
      const float c0 = mx[1] - ix[1] * mx[0], c1 = mx[2] - ix[2] * mx[0], c2 = mx[3] - ix[3] * mx[0];
      const float a0 = va[0] * c0 + va[1] * c1 + va[2] * c2;
      const float a1 = va[1] * c0 + va[3] * c1 + vb[0] * c2;
      const float a2 = va[2] * c0 + vb[0] * c1 + vb[1] * c2;
      float* cx = c + 4 * x;
      cx[0] = mx[0] - a0 * ix[1] - a1 * ix[2] - a2 * ix[3], cx[1] = a0, cx[2] = a1, cx[3] = a2;
    }
  }
  boxMean(coefficients_, radius_, out_ - mid_.tl(), meanCoefficients_);
  // q = mean(b) + mean(a) . I
  q.create(out_.size(), CV_32F);
  for (int y = 0; y < out_.height; ++y) {
    const float* c = meanCoefficients_.ptr<float>(y);
    const float* g = guide_.ptr<float>(out_.y + y) + 4 * out_.x;
    float* o = q.ptr<float>(y);
    int x = 0;
    for (; x + 4 <= out_.width; x += 4) {
      v_float32x4 b, a0, a1, a2, one, gb, gg, gr;
      cv::v_load_deinterleave(c + 4 * x, b, a0, a1, a2);
      cv::v_load_deinterleave(g + 4 * x, one, gb, gg, gr);
      cv::v_store(o + x, b + a0 * gb + a1 * gg + a2 * gr);
    }
    for (; x < out_.width; ++x)
      o[x] = c[4 * x] + c[4 * x + 1] * g[4 * x + 1] + c[4 * x + 2] * g[4 * x + 2] + c[4 * x + 3] * g[4 * x + 3];
  }
}

}  // namespace orchard::stereo::detail
