#include "stereo/matchers/guided_filter.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/core/hal/intrin.hpp>

#include "stereo/matchers/fast_filters.h"

namespace orchard::stereo::detail {

namespace {

// Means of s x s blocks aligned to the image's grid: the guide's pixel (0, 0)
// is the image's `phase` within its block, so cell (X, Y) covers the guide's
// columns [X s - phase.x, (X + 1) s - phase.x) and the same for rows, cut to
// the guide (the image's edge cells are partial). Aligning to the image, not
// to the crop, makes a box's result the full image's. CV_32F, 1 or 4 channels.
cv::Size gridSize(cv::Size in, int s, cv::Point phase) {
  return {(in.width + phase.x + s - 1) / s, (in.height + phase.y + s - 1) / s};
}

void blockMeans(const cv::Mat& in, int s, cv::Point phase, cv::Mat& out) {
  const int cn = in.channels();
  CV_Assert(out.size() == gridSize(in.size(), s, phase) && out.type() == in.type());
  const int W = in.cols, L = W * cn;
  thread_local std::vector<float> rowSums;
  rowSums.resize(static_cast<std::size_t>(L));
  float* sums = rowSums.data();
  // Cells wholly inside the guide, in x: [fullFrom, fullTo).
  const int fullFrom = phase.x == 0 ? 0 : 1, fullTo = (W + phase.x) / s;
  for (int Y = 0; Y < out.rows; ++Y) {
    const int y0 = std::max(0, Y * s - phase.y), y1 = std::min(in.rows, (Y + 1) * s - phase.y);
    std::copy(in.ptr<float>(y0), in.ptr<float>(y0) + L, sums);
    for (int y = y0 + 1; y < y1; ++y) {
      const float* r = in.ptr<float>(y);
      for (int i = 0; i < L; ++i) sums[i] += r[i];
    }
    float* o = out.ptr<float>(Y);
    const auto cell = [&](int X, int x0, int x1) {
      const float scale = 1.0f / static_cast<float>((y1 - y0) * (x1 - x0));
      for (int c = 0; c < cn; ++c) {
        float t = 0;
        for (int x = x0; x < x1; ++x) t += sums[x * cn + c];
        o[X * cn + c] = t * scale;
      }
    };
    if (s == 2 && cn == 1) {  // every slice: the common case, without the inner loops
      const float scale = 1.0f / static_cast<float>(2 * (y1 - y0));
      for (int X = fullFrom; X < fullTo; ++X) {
        const int x = 2 * X - phase.x;
        o[X] = (sums[x] + sums[x + 1]) * scale;
      }
    } else {
      for (int X = fullFrom; X < fullTo; ++X) cell(X, X * s - phase.x, (X + 1) * s - phase.x);
    }
    // The partial cells at the guide's edges (one cell may be both).
    const auto edge = [&](int X) { cell(X, std::max(0, X * s - phase.x), std::min(W, (X + 1) * s - phase.x)); };
    if (fullFrom == 1) edge(0);
    if (fullTo < out.cols && out.cols - 1 >= fullFrom) edge(out.cols - 1);
  }
}

// Where the guide's pixel x (at x + phase in the blocks' frame) falls
// between grid cells: cell k and k + 1 with weight f on k + 1 (cell centres
// at s k + (s - 1) / 2 in that frame), clamped to the n cells.
struct Tap {
  int k;
  float f;
};
Tap tapOf(int x, int phase, int s, int n) {
  const double u = (x + phase + 0.5) / s - 0.5;
  int k = static_cast<int>(std::floor(u));
  float f = static_cast<float>(u - k);
  if (k < 0) k = 0, f = 0.f;
  if (k >= n - 1) k = n - 1, f = 0.f;
  return {k, f};
}

}  // namespace

ColourGuidedFilter::ColourGuidedFilter(const cv::Mat& colour, int radius, double eps, cv::Rect out, int subsample,
                                       cv::Point origin)
    : subsample_(std::max(1, subsample)) {
  CV_Assert(colour.type() == CV_32FC3);
  const cv::Rect all(0, 0, colour.cols, colour.rows);
  out_ = out.empty() ? all : out & all;
  const int s = subsample_;
  // r / s on the grid, at least 1 (He & Sun: r' = r / s).
  radius_ = s == 1 ? radius : std::max(1, radius / s);
  guide_ = scratch(Scratch::kGuide, colour.rows, colour.cols, CV_32FC4);
  for (int y = 0; y < colour.rows; ++y) {
    const float* g = colour.ptr<float>(y);
    float* o = guide_.ptr<float>(y);
    for (int x = 0; x < colour.cols; ++x, g += 3, o += 4) o[0] = 1.f, o[1] = g[0], o[2] = g[1], o[3] = g[2];
  }
  cv::Mat guide = colour;  // the grid's B, G, R (CV_32FC3)
  if (s == 1) {
    grid_ = guide_;
    cells_ = out_;
  } else {
    CV_Assert(origin.x >= 0 && origin.y >= 0);
    phase_ = cv::Point(origin.x % s, origin.y % s);
    const cv::Size cells = gridSize(colour.size(), s, phase_);
    grid_ = scratch(Scratch::kGuideGrid, cells.height, cells.width, CV_32FC4);
    blockMeans(guide_, s, phase_, grid_);
    guide.create(grid_.size(), CV_32FC3);
    int from[] = {1, 0, 2, 1, 3, 2};
    cv::mixChannels(&grid_, 1, &guide, 1, from, 3);
    const Tap first = tapOf(out_.x, phase_.x, s, grid_.cols);
    const Tap last = tapOf(out_.x + out_.width - 1, phase_.x, s, grid_.cols);
    const Tap top = tapOf(out_.y, phase_.y, s, grid_.rows);
    const Tap bottom = tapOf(out_.y + out_.height - 1, phase_.y, s, grid_.rows);
    cells_ = cv::Rect(cv::Point(first.k, top.k), cv::Point(last.k + 2, bottom.k + 2)) &
             cv::Rect(0, 0, grid_.cols, grid_.rows);
  }
  if (s > 1) {
    // Each output column's two cells (on cells_) and weight, for every slice.
    columns_.resize(static_cast<std::size_t>(out_.width));
    for (int x = 0; x < out_.width; ++x) {
      const Tap t = tapOf(out_.x + x, phase_.x, s, grid_.cols);
      columns_[static_cast<std::size_t>(x)] = {t.k - cells_.x, std::min(t.k + 1 - cells_.x, cells_.width - 1), t.f};
    }
  }
  const cv::Rect cellsAll(0, 0, grid_.cols, grid_.rows);
  mid_ = cv::Rect(cells_.x - radius_, cells_.y - radius_, cells_.width + 2 * radius_, cells_.height + 2 * radius_) &
         cellsAll;
  int rows = grid_.rows, cols = grid_.cols;
  // Every per-pixel quantity is a 4-lane vector so the slice loops vectorise:
  // guide [1, B, G, R], its window mean [0, mB, mG, mR].
  meanI_ = scratch(Scratch::kGuideMean, mid_.height, mid_.width, CV_32FC4);
  boxMean(grid_, radius_, mid_, meanI_);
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

void ColourGuidedFilter::filter(const cv::Mat& input, cv::Mat& q) const {
  CV_Assert(input.type() == CV_32F && input.size() == guide_.size());
  // This thread's buffers (CV_32FC4).
  cv::Mat means = scratch(Scratch::kMeans, mid_.height, mid_.width, CV_32FC4);
  cv::Mat coefficients = scratch(Scratch::kCoefficients, mid_.height, mid_.width, CV_32FC4);
  cv::Mat meanCoefficients = scratch(Scratch::kMeanCoefficients, cells_.height, cells_.width, CV_32FC4);
  cv::Mat p = input;
  if (subsample_ > 1) {
    p = scratch(Scratch::kGridInput, grid_.rows, grid_.cols, CV_32F);
    blockMeans(input, subsample_, phase_, p);
  }
  // Window means of [p, p B, p G, p R].
  boxMeanOfProducts(p, grid_, radius_, mid_, means);
  // cov(I, p)_c = mean(I_c p) - mean(I_c) mean(p); a = inverse * cov;
  // b = mean(p) - a . mean(I). Stored as [b, a_B, a_G, a_R]; four pixels
  // at a time, one vector per quantity.
  using cv::v_float32x4;
  for (int y = 0; y < mid_.height; ++y) {
    const float* m = means.ptr<float>(y);
    const float* mi = meanI_.ptr<float>(y);
    const float* ia = inverseA_.ptr<float>(y);
    const float* ib = inverseB_.ptr<float>(y);
    float* c = coefficients.ptr<float>(y);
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
  boxMean(coefficients, radius_, cells_ - mid_.tl(), meanCoefficients);
  // q = mean(b) + mean(a) . I
  q.create(out_.size(), CV_32F);
  cv::Mat upsampled;
  if (subsample_ > 1) {
    upsampled = scratch(Scratch::kUpsampled, out_.height, out_.width, CV_32FC4);
    upsample(meanCoefficients, upsampled);
  }
  const cv::Mat& full = subsample_ > 1 ? upsampled : meanCoefficients;
  for (int y = 0; y < out_.height; ++y) {
    const float* c = full.ptr<float>(y);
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

int ColourGuidedFilter::reach(int radius, int subsample) {
  if (subsample <= 1) return 2 * radius;
  const int r = std::max(1, radius / subsample);
  // Two windows of r cells, one cell of interpolation, s - 1 pixels of a
  // partial block at the crop's edge.
  return subsample * (2 * r + 1) + subsample - 1;
}

void ColourGuidedFilter::upsample(const cv::Mat& cells, cv::Mat& out) const {
  // Bilinear: first between two rows of cells, then along the row with the
  // column taps fixed at construction.
  thread_local std::vector<float> rowBuffer;
  rowBuffer.resize(static_cast<std::size_t>(4 * cells_.width));
  float* r = rowBuffer.data();
  using cv::v_float32x4;
  for (int y = 0; y < out_.height; ++y) {
    const Tap t = tapOf(out_.y + y, phase_.y, subsample_, grid_.rows);
    const float* a = cells.ptr<float>(t.k - cells_.y);
    const float* b = cells.ptr<float>(std::min(t.k + 1 - cells_.y, cells_.height - 1));
    const v_float32x4 fy = cv::v_setall_f32(t.f);
    for (int k = 0; k < cells_.width; ++k) {
      const v_float32x4 va = cv::v_load(a + 4 * k);
      cv::v_store(r + 4 * k, va + fy * (cv::v_load(b + 4 * k) - va));
    }
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out_.width; ++x) {
      const ColumnTap& c = columns_[static_cast<std::size_t>(x)];
      const v_float32x4 va = cv::v_load(r + 4 * c.k);
      cv::v_store(o + 4 * x, va + cv::v_setall_f32(c.f) * (cv::v_load(r + 4 * c.next) - va));
    }
  }
}

}  // namespace orchard::stereo::detail
