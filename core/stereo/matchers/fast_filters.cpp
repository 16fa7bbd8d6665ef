#include "stereo/matchers/fast_filters.h"

#include <algorithm>
#include <array>
#include <limits>
#include <opencv2/core/hal/intrin.hpp>
#include <vector>

namespace orchard::stereo::detail {
namespace {

// Reflection without repeating the edge (cv::BORDER_REFLECT_101).
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

std::vector<float>& rowBuffer(int which, std::size_t size) {
  thread_local std::array<std::vector<float>, 3> rows;
  std::vector<float>& r = rows[static_cast<std::size_t>(which)];
  if (r.size() < size) r.resize(size);
  return r;
}

// Vertical window sums of rows at.y .. at.y + at.height - 1 (all columns),
// into consecutive rows of `v` (at.height x W * cn floats).
void verticalSums(const cv::Mat& in, int r, const cv::Rect& at, float* v) {
  const int H = in.rows, L = in.cols * in.channels();
  std::fill(v, v + L, 0.f);
  for (int k = -r; k <= r; ++k) {
    const float* s = in.ptr<float>(reflect101(at.y + k, H));
    for (int i = 0; i < L; ++i) v[i] += s[i];
  }
  for (int y = 1; y < at.height; ++y) {
    const float* prev = v + static_cast<std::size_t>(y - 1) * L;
    float* cur = v + static_cast<std::size_t>(y) * L;
    const float* add = in.ptr<float>(reflect101(at.y + y + r, H));
    const float* sub = in.ptr<float>(reflect101(at.y + y - r - 1, H));
    for (int i = 0; i < L; ++i) cur[i] = prev[i] + add[i] - sub[i];
  }
}

// The columns at.x - r .. at.x + at.width + r - 1 of a row of vertical sums,
// reflected at the image's edges: every output window lies inside.
void extendRow(const float* row, int W, int cn, int r, const cv::Rect& at, float* e) {
  const int x0 = at.x - r, n = at.width + 2 * r;
  const int a = std::max(0, x0), b = std::min(W, x0 + n);  // the part inside: one copy
  std::copy(row + static_cast<std::size_t>(a) * cn, row + static_cast<std::size_t>(b) * cn,
            e + static_cast<std::size_t>(a - x0) * cn);
  for (int j = 0; j < n; ++j) {
    const int x = x0 + j;
    if (x >= a && x < b) {
      j = b - x0 - 1;
      continue;
    }
    const float* s = row + static_cast<std::size_t>(reflect101(x, W)) * cn;
    std::copy(s, s + cn, e + static_cast<std::size_t>(j) * cn);
  }
}

// Horizontal window means of four interleaved channels from their vertical
// sums (at.height rows of 4 W floats): running sums with one 4-lane vector
// per pixel, two rows at a time so that two dependency chains overlap.
void horizontalMeans4(const float* vertical, int W, int r, const cv::Rect& at, cv::Mat& out) {
  const int L = 4 * W, EW = at.width + 2 * r;
  std::vector<float>& extended = rowBuffer(1, static_cast<std::size_t>(2) * EW * 4);
  const cv::v_float32x4 scale = cv::v_setall_f32(1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1)));
  const int span = 2 * r + 1;
  for (int y = 0; y < at.height; y += 2) {
    const bool pair = y + 1 < at.height;
    float* e0 = extended.data();
    float* e1 = e0 + EW * 4;
    extendRow(vertical + static_cast<std::size_t>(y) * L, W, 4, r, at, e0);
    if (pair) extendRow(vertical + static_cast<std::size_t>(y + 1) * L, W, 4, r, at, e1);
    cv::v_float32x4 s0 = cv::v_setzero_f32(), s1 = cv::v_setzero_f32();
    for (int u = 0; u < span; ++u) {
      s0 = s0 + cv::v_load(e0 + 4 * u);
      if (pair) s1 = s1 + cv::v_load(e1 + 4 * u);
    }
    float* o0 = out.ptr<float>(y);
    float* o1 = pair ? out.ptr<float>(y + 1) : nullptr;
    for (int x = 0; x < at.width; ++x) {
      cv::v_store(o0 + 4 * x, s0 * scale);
      if (pair) cv::v_store(o1 + 4 * x, s1 * scale);
      if (x + 1 == at.width) break;
      s0 = s0 + cv::v_load(e0 + 4 * (x + span)) - cv::v_load(e0 + 4 * x);
      if (pair) s1 = s1 + cv::v_load(e1 + 4 * (x + span)) - cv::v_load(e1 + 4 * x);
    }
  }
}

void boxMean4(const cv::Mat& in, int r, const cv::Rect& at, cv::Mat& out) {
  std::vector<float>& vertical = rowBuffer(0, static_cast<std::size_t>(at.height) * 4 * in.cols);
  verticalSums(in, r, at, vertical.data());
  horizontalMeans4(vertical.data(), in.cols, r, at, out);
}

}  // namespace

cv::Mat scratch(Scratch slot, int rows, int cols, int type) {
  thread_local std::array<cv::Mat, static_cast<std::size_t>(Scratch::kCount)> pool;
  cv::Mat& buffer = pool[static_cast<std::size_t>(slot)];
  const std::size_t need = static_cast<std::size_t>(rows) * cols * CV_ELEM_SIZE(type);
  // Grow only, with some headroom: sizes vary a little from call to call.
  if (buffer.total() < need) buffer.create(1, static_cast<int>(need + need / 4 + 64), CV_8U);
  return cv::Mat(rows, cols, type, buffer.data);
}

void boxMean(const cv::Mat& in, int r, cv::Mat& out) { boxMean(in, r, cv::Rect(0, 0, in.cols, in.rows), out); }

void boxMean(const cv::Mat& in, int r, const cv::Rect& at, cv::Mat& out) {
  CV_Assert(in.depth() == CV_32F && r >= 0 && (at & cv::Rect(0, 0, in.cols, in.rows)) == at);
  out.create(at.size(), in.type());
  CV_Assert(out.data != in.data);
  const int cn = in.channels();
  if (cn == 4) return boxMean4(in, r, at, out);
  const int W = in.cols, L = W * cn, OL = at.width * cn, EL = (at.width + 2 * r) * cn;
  const float norm = 1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1));
  std::vector<float>& vertical = rowBuffer(0, static_cast<std::size_t>(at.height) * L);
  verticalSums(in, r, at, vertical.data());
  std::vector<float>& extended = rowBuffer(1, static_cast<std::size_t>(EL));
  std::vector<float>& prefix = rowBuffer(2, static_cast<std::size_t>(EL + cn));
  const bool direct = cn == 1 && r <= 4;  // short windows: summing shifted rows vectorises better
  for (int y = 0; y < at.height; ++y) {
    float* e = extended.data();
    extendRow(vertical.data() + static_cast<std::size_t>(y) * L, W, cn, r, at, e);
    float* o = out.ptr<float>(y);
    if (direct) {
      for (int i = 0; i < OL; ++i) o[i] = e[i];
      for (int u = 1; u <= 2 * r; ++u)
        for (int i = 0; i < OL; ++i) o[i] += e[i + u];
      for (int i = 0; i < OL; ++i) o[i] *= norm;
    } else {
      float* p = prefix.data();
      for (int c = 0; c < cn; ++c) p[c] = 0.f;
      for (int i = 0; i < EL; ++i) p[i + cn] = p[i] + e[i];  // cn interleaved chains
      const int span = (2 * r + 1) * cn;
      for (int i = 0; i < OL; ++i) o[i] = (p[i + span] - p[i]) * norm;
    }
  }
}

void boxMeanOfProducts(const cv::Mat& p, const cv::Mat& g, int r, const cv::Rect& at, cv::Mat& out) {
  CV_Assert(p.type() == CV_32F && g.type() == CV_32FC4 && p.size() == g.size());
  CV_Assert(r >= 0 && (at & cv::Rect(0, 0, p.cols, p.rows)) == at);
  out.create(at.size(), CV_32FC4);
  const int H = p.rows, W = p.cols, L = 4 * W;
  std::vector<float>& vertical = rowBuffer(0, static_cast<std::size_t>(at.height) * L);
  float* v = vertical.data();
  // Vertical sums of p g, the products formed as the rows enter and leave.
  const auto accumulate = [&](float* row, int y, float sign) {
    const float* s = p.ptr<float>(reflect101(y, H));
    const float* gg = g.ptr<float>(reflect101(y, H));
    for (int x = 0; x < W; ++x) {
      const cv::v_float32x4 prod = cv::v_load(gg + 4 * x) * cv::v_setall_f32(sign * s[x]);
      cv::v_store(row + 4 * x, cv::v_load(row + 4 * x) + prod);
    }
  };
  std::fill(v, v + L, 0.f);
  for (int k = -r; k <= r; ++k) accumulate(v, at.y + k, 1.f);
  for (int y = 1; y < at.height; ++y) {
    float* cur = v + static_cast<std::size_t>(y) * L;
    std::copy(cur - L, cur, cur);
    accumulate(cur, at.y + y + r, 1.f);
    accumulate(cur, at.y + y - r - 1, -1.f);
  }
  horizontalMeans4(v, W, r, at, out);
}

void minFilter(const cv::Mat& in, int r, const cv::Rect& at, cv::Mat& out) {
  CV_Assert(in.type() == CV_32F && r >= 0 && (at & cv::Rect(0, 0, in.cols, in.rows)) == at);
  out.create(at.size(), in.type());
  CV_Assert(out.data != in.data);
  const int H = in.rows, W = in.cols;
  const float inf = std::numeric_limits<float>::infinity();
  // Columns at.x - r .. at.x + at.width + r - 1, +inf outside the image.
  const int x0 = at.x - r, EW = at.width + 2 * r;
  const int a = std::max(0, x0), b = std::min(W, x0 + EW);
  std::vector<float>& padded = rowBuffer(1, static_cast<std::size_t>(EW));
  std::fill(padded.begin(), padded.begin() + EW, inf);
  float* m = padded.data() + (a - x0);
  for (int y = 0; y < at.height; ++y) {
    // Vertical min over the rows of the window inside the image.
    const int yc = at.y + y;
    const float* first = in.ptr<float>(std::max(0, yc - r));
    std::copy(first + a, first + b, m);
    for (int v = std::max(0, yc - r) + 1; v <= std::min(H - 1, yc + r); ++v) {
      const float* s = in.ptr<float>(v) + a;
      for (int x = 0; x < b - a; ++x) m[x] = std::min(m[x], s[x]);
    }
    // Horizontal min; the +inf padding stands for the outside.
    float* o = out.ptr<float>(y);
    const float* p = padded.data();
    for (int x = 0; x < at.width; ++x) o[x] = p[x];
    for (int u = 1; u <= 2 * r; ++u)
      for (int x = 0; x < at.width; ++x) o[x] = std::min(o[x], p[x + u]);
  }
}

}  // namespace orchard::stereo::detail
