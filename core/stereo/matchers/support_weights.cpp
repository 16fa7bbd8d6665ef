#include "stereo/matchers/support_weights.h"
#include "framework/parallel_for.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace orchard::stereo::detail {
namespace {

struct Context {
  const MatchInput& in;
  const SupportWeights& weights;
  const SupportJob& job;
  const cv::Mat& mask;
  const cv::Rect& box;
  DisparityRange range;
  cv::Mat& out;
};

// Truncated AD of disparity d at reference pixel (x, y), 8-bit levels, with
// the shared border rule: left of x = d the cost of column d is used.
inline float truncatedAd(const cv::Mat& ref, const cv::Mat& tgt, int y, int x, int d, float cap) {
  const int xs = std::max(x, d);
  const uchar* p = ref.ptr<uchar>(y) + 3 * xs;
  const uchar* q = tgt.ptr<uchar>(y) + 3 * (xs - d);
  const int s = std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
  return std::min(static_cast<float>(s), cap);
}

// Rows [ys, ye) of the box: every offset of the window, every disparity.
void matchStrip(const Context& c, int ys, int ye) {
  const int S = ye - ys, r = c.job.radius, nd = c.range.count(), d0 = c.range.first;
  const int imageW = c.in.reference.cols, imageH = c.in.reference.rows;
  // Only the mask's span of each row is aggregated.
  std::vector<int> x0(static_cast<std::size_t>(S), 0), x1(static_cast<std::size_t>(S), 0);
  int ux0 = std::numeric_limits<int>::max(), ux1 = std::numeric_limits<int>::min();
  for (int y = 0; y < S; ++y) {
    const uchar* m = c.mask.ptr<uchar>(ys + y);
    int a = c.box.x, b = c.box.x + c.box.width;
    while (a < b && !m[a]) ++a;
    while (b > a && !m[b - 1]) --b;
    x0[static_cast<std::size_t>(y)] = a, x1[static_cast<std::size_t>(y)] = b;
    if (a < b) ux0 = std::min(ux0, a), ux1 = std::max(ux1, b);
  }
  if (ux0 >= ux1) return;
  const int W = ux1 - ux0;
  // Raw costs over the strip grown by the window, zero outside the image
  // (their weight is zero there).
  const int eh = S + 2 * r, ew = W + 2 * r;
  std::vector<float> e(static_cast<std::size_t>(nd) * eh * ew, 0.f);
  for (int k = 0; k < nd; ++k)
    for (int row = 0; row < eh; ++row) {
      const int y = ys - r + row;
      if (y < 0 || y >= imageH) continue;
      float* er = e.data() + (static_cast<std::size_t>(k) * eh + row) * ew;
      for (int col = 0; col < ew; ++col) {
        const int x = ux0 - r + col;
        if (x >= 0 && x < imageW) er[col] = truncatedAd(c.in.reference, c.in.target, y, x, d0 + k, c.job.truncation);
      }
    }
  std::vector<float> num(static_cast<std::size_t>(nd) * S * W, 0.f), den(num.size(), 0.f);
  // Target pixels x - d for x in the span and d in the range.
  const int tx0 = ux0 - (d0 + nd - 1), tw = W + nd - 1;
  cv::Mat wr, wt;
  const bool both = c.weights.usesTarget();
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      c.weights.reference(dy, dx, cv::Rect(ux0, ys, W, S), wr);
      if (both) c.weights.target(dy, dx, cv::Rect(tx0, ys, tw, S), wt);
      for (int k = 0; k < nd; ++k) {
        const int d = d0 + k;
        for (int y = 0; y < S; ++y) {
          const int a = x0[static_cast<std::size_t>(y)] - ux0, b = x1[static_cast<std::size_t>(y)] - ux0;
          if (a >= b) continue;
          const float* __restrict wrRow = wr.ptr<float>(y);
          const float* __restrict eRow =
              e.data() + (static_cast<std::size_t>(k) * eh + y + r + dy) * ew + r + dx;
          float* __restrict nRow = num.data() + (static_cast<std::size_t>(k) * S + y) * W;
          float* __restrict dRow = den.data() + (static_cast<std::size_t>(k) * S + y) * W;
          if (both) {
            const float* __restrict wtRow = wt.ptr<float>(y) + (ux0 - d - tx0);
            for (int x = a; x < b; ++x) {
              const float w = wrRow[x] * wtRow[x];
              nRow[x] += w * eRow[x];
              dRow[x] += w;
            }
          } else {
            for (int x = a; x < b; ++x) {
              nRow[x] += wrRow[x] * eRow[x];
              dRow[x] += wrRow[x];
            }
          }
        }
      }
    }
  for (int y = 0; y < S; ++y) {
    const uchar* m = c.mask.ptr<uchar>(ys + y);
    float* o = c.out.ptr<float>(ys + y);
    for (int x = x0[static_cast<std::size_t>(y)]; x < x1[static_cast<std::size_t>(y)]; ++x) {
      if (!m[x]) continue;
      float best = std::numeric_limits<float>::infinity();
      int bestD = -1;
      for (int k = 0; k < nd; ++k) {
        const std::size_t i = (static_cast<std::size_t>(k) * S + y) * W + (x - ux0);
        if (den[i] <= 0) continue;
        const float cost = num[i] / den[i];
        if (cost < best) best = cost, bestD = d0 + k;  // strict: ties keep the smaller d
      }
      if (bestD >= 0) o[x] = static_cast<float>(bestD);
    }
  }
}

}  // namespace

cv::Mat supportWeightMatch(const MatchInput& in, const SupportWeights& weights, const SupportJob& job) {
  const Region region = outputRegion(in);
  const DisparityRange range = disparityRange(in);
  cv::Mat out = nanImage(in.reference.size());
  if (range.count() <= 0) return out;
  for (const cv::Rect& box : workBoxes(region, job.radius)) {
    const Context c{in, weights, job, region.mask, box, range, out};
    const int strips = (box.height + job.stripRows - 1) / job.stripRows;
    parallelFor(cv::Range(0, strips), [&](const cv::Range& rs) {
      for (int s = rs.start; s < rs.end; ++s)
        matchStrip(c, box.y + s * job.stripRows, std::min(box.y + box.height, box.y + (s + 1) * job.stripRows));
    });
  }
  return out;
}

}  // namespace orchard::stereo::detail
