#include "stereo/matchers/cost_volume.h"
#include "framework/parallel_for.h"
#include "framework/worker_threads.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#include <vector>

#include "stereo/matchers/fast_filters.h"

namespace orchard::stereo::detail {
namespace {

// Slice d over `area`: the matcher's pixel cost on the columns that have a
// target pixel, then the first of them copied into the columns left of it.
void computeSlice(const CostVolumeJob& job, const cv::Rect& area, int d, cv::Mat& cost,
                  cv::Mat& column) {
  cost.create(area.size(), CV_32F);
  const int first = std::max(area.x, d);  // first column whose target pixel exists
  const int split = first - area.x;       // columns of the area left of it
  if (split < area.width) {
    cv::Mat valid = cost.colRange(split, area.width);
    job.pixelCost(d, cv::Rect(first, area.y, area.width - split, area.height), valid);
    for (int c = 0; c < split; ++c) cost.col(split).copyTo(cost.col(c));
  } else {
    // The whole area lies left of d: every column repeats the cost at x = d.
    column.create(area.height, 1, CV_32F);
    job.pixelCost(d, cv::Rect(d, area.y, 1, area.height), column);
    for (int c = 0; c < area.width; ++c) column.copyTo(cost.col(c));
  }
}

template <int CN>
void meanAbsDiffN(const cv::Mat& a, const cv::Mat& b, float cap, cv::Mat& out) {
  const float scale = 1.0f / CN;
  const float limit = cap > 0 ? cap : std::numeric_limits<float>::infinity();
  for (int y = 0; y < a.rows; ++y) {
    const float* p = a.ptr<float>(y);
    const float* q = b.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < a.cols; ++x) {
      float s = 0;
      for (int c = 0; c < CN; ++c) s += std::abs(p[CN * x + c] - q[CN * x + c]);
      o[x] = std::min(s * scale, limit);
    }
  }
}

}  // namespace

cv::Mat Band::referenceAt(const cv::Rect& cols) const {
  return reference(cv::Rect(cols.x - referenceX0, cols.y - y0, cols.width, cols.height));
}

cv::Mat Band::targetAt(const cv::Rect& cols, int d) const {
  return target(cv::Rect(cols.x - d - targetX0, cols.y - y0, cols.width, cols.height));
}

Band makeBand(const cv::Mat& reference, const cv::Mat& target, const cv::Rect& area,
              const DisparityRange& range, int context, int type, const Conversion& convert) {
  const int w = reference.cols;
  // Reference: the area, and column d itself for the disparities d beyond the
  // area's right edge (computeSlice's fallback); target: x - d over all pairs.
  const int refEnd = std::min(w, std::max(area.x + area.width, range.last));
  const int tgtBegin = std::max(0, area.x - (range.last - 1));
  const int tgtEnd = std::max(1, area.x + area.width - range.first);
  const auto crop = [&](const cv::Mat& image, int x0, int x1, int& origin, Scratch slot) {
    const int a = std::max(0, x0 - context), b = std::min(w, x1 + context);
    origin = a;
    cv::Mat out = scratch(slot, area.height, b - a, type);
    convert(image(cv::Rect(a, area.y, b - a, area.height)), out);
    return out;
  };
  Band band;
  band.y0 = area.y;
  band.reference = crop(reference, area.x, refEnd, band.referenceX0, Scratch::kBandReference);
  band.target = crop(target, tgtBegin, tgtEnd, band.targetX0, Scratch::kBandTarget);
  return band;
}

Band derivedBand(const Band& band, int type, const Conversion& derive) {
  Band out = band;
  out.reference = scratch(Scratch::kDerivedReference, band.reference.rows, band.reference.cols, type);
  out.target = scratch(Scratch::kDerivedTarget, band.target.rows, band.target.cols, type);
  derive(band.reference, out.reference);
  derive(band.target, out.target);
  return out;
}

void unitFloat(const cv::Mat& bgr8, cv::Mat& out) { bgr8.convertTo(out, CV_32F, 1.0 / 255.0); }

void meanAbsDiff(const cv::Mat& a, const cv::Mat& b, float cap, cv::Mat& out) {
  CV_Assert(a.size() == b.size() && a.type() == b.type() && a.depth() == CV_32F);
  out.create(a.size(), CV_32F);
  switch (a.channels()) {
    case 1: meanAbsDiffN<1>(a, b, cap, out); break;
    case 3: meanAbsDiffN<3>(a, b, cap, out); break;
    default: CV_Error(cv::Error::StsBadArg, "meanAbsDiff: 1 or 3 channels");
  }
}

cv::Rect jobArea(const CostVolumeJob& job, cv::Size imageSize) {
  return grow(job.box, job.margin, imageSize);
}

TargetWinners::TargetWinners(cv::Size imageSize)
    : cost(imageSize, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity())), disparity(nanImage(imageSize)) {}

namespace {

// The winners of disparities [first, last) of a job: the reference's on the
// box; the target's (when wanted) on the box's rows, over the columns its
// pixels can pair with, box.x - (range.last - 1) onwards.
struct Winners {
  cv::Mat cost, disparity, targetCost, targetDisparity;
};

// best[i], at[i] = cost[i], d where cost[i] < best[i] (strict: a tie keeps
// the earlier, smaller disparity) and use[i] != 0 (null: everywhere). Four
// at a time: GCC keeps the scalar form's branches.
void keepLess(const float* cost, float* best, float* at, int n, float d, const uchar* use) {
  using cv::v_float32x4;
  const v_float32x4 vd = cv::v_setall_f32(d);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const v_float32x4 c = cv::v_load(cost + i), b = cv::v_load(best + i);
    v_float32x4 better = c < b;
    // Four bytes as four lanes (not v_load_expand_q: it loads them as one
    // int from an address that need not be aligned for one).
    if (use)
      better = better & cv::v_reinterpret_as_f32(cv::v_uint32x4(use[i], use[i + 1], use[i + 2], use[i + 3]) !=
                                                 cv::v_setzero_u32());
    cv::v_store(best + i, cv::v_select(better, c, b));
    cv::v_store(at + i, cv::v_select(better, vd, cv::v_load(at + i)));
  }
  for (; i < n; ++i)
    if ((!use || use[i]) && cost[i] < best[i]) best[i] = cost[i], at[i] = d;
}

Winners winnersOf(const CostVolumeJob& job, cv::Size imageSize, int first, int last, const TargetWinners* target) {
  const float inf = std::numeric_limits<float>::infinity();
  const cv::Rect& box = job.box;
  Winners w;
  w.cost = cv::Mat(box.size(), CV_32F, cv::Scalar(inf));
  w.disparity = nanImage(box.size());
  const int targetX0 = box.x - (job.range.last - 1);
  if (target) {
    w.targetCost = cv::Mat(box.height, box.width + job.range.count() - 1, CV_32F, cv::Scalar(inf));
    w.targetDisparity = nanImage(w.targetCost.size());
  }
  const cv::Rect area = jobArea(job, imageSize);
  const cv::Rect inArea = box - area.tl();
  // This thread's slice buffers.
  cv::Mat cost = scratch(Scratch::kCost, area.height, area.width, CV_32F);
  cv::Mat aggregated = scratch(Scratch::kAggregated, box.height, box.width, CV_32F);
  cv::Mat column = scratch(Scratch::kColumn, area.height, 1, CV_32F);
  for (int d = first; d < last; ++d) {
    computeSlice(job, area, d, cost, column);
    if (job.aggregate) job.aggregate(cost, inArea, aggregated);
    const cv::Mat slice = job.aggregate ? aggregated : cost(inArea);
    const float fd = static_cast<float>(d);
    for (int y = 0; y < box.height; ++y) {
      const float* c = slice.ptr<float>(y);
      keepLess(c, w.cost.ptr<float>(y), w.disparity.ptr<float>(y), box.width, fd, nullptr);
      if (!target) continue;
      // Target column x - d exists from x = d on; the columns are
      // consecutive, so the update is the same kind of loop.
      const int x0 = std::max(0, d - box.x);
      const int t0 = box.x + x0 - d - targetX0;
      const uchar* from = target->candidates.empty() ? nullptr : target->candidates.ptr<uchar>(box.y + y) + box.x + x0;
      keepLess(c + x0, w.targetCost.ptr<float>(y) + t0, w.targetDisparity.ptr<float>(y) + t0, box.width - x0, fd,
               from);
    }
  }
  return w;
}

// Into `into`, the better of each pixel; ties to the smaller disparity.
void keepBetter(const cv::Mat& cost, const cv::Mat& disparity, cv::Mat into, cv::Mat intoDisparity) {
  for (int y = 0; y < cost.rows; ++y) {
    const float* c = cost.ptr<float>(y);
    const float* d = disparity.ptr<float>(y);
    float* b = into.ptr<float>(y);
    float* bd = intoDisparity.ptr<float>(y);
    for (int x = 0; x < cost.cols; ++x)
      if (c[x] < b[x] || (c[x] == b[x] && d[x] < bd[x])) b[x] = c[x], bd[x] = d[x];
  }
}

}  // namespace

cv::Mat winnerTakesAll(const CostVolumeJob& job, cv::Size imageSize, TargetWinners* target) {
  const int count = job.range.count();
  if (count <= 0) return nanImage(job.box.size());
  // Contiguous runs of disparities, one per thread; merged in ascending
  // order below, so the ties fall as in one run.
  const int parts = job.parallel ? std::clamp(count / 8, 1, workerThreads()) : 1;
  std::vector<Winners> winners(static_cast<std::size_t>(parts));
  const auto run = [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const int first = job.range.first + count * k / parts, last = job.range.first + count * (k + 1) / parts;
      winners[static_cast<std::size_t>(k)] = winnersOf(job, imageSize, first, last, target);
    }
  };
  if (parts == 1)
    run(cv::Range(0, 1));
  else
    parallelFor(cv::Range(0, parts), run, parts);
  Winners& all = winners.front();
  for (std::size_t k = 1; k < winners.size(); ++k) {
    keepBetter(winners[k].cost, winners[k].disparity, all.cost, all.disparity);
    if (target) keepBetter(winners[k].targetCost, winners[k].targetDisparity, all.targetCost, all.targetDisparity);
  }
  if (target) {
    // The target columns that exist in the image.
    const int targetX0 = job.box.x - (job.range.last - 1);
    const cv::Rect inImage = cv::Rect(targetX0, job.box.y, all.targetCost.cols, job.box.height) &
                             cv::Rect(0, 0, imageSize.width, imageSize.height);
    const cv::Rect local = inImage - cv::Point(targetX0, job.box.y);
    keepBetter(all.targetCost(local), all.targetDisparity(local), target->cost(inImage), target->disparity(inImage));
  }
  return all.disparity;
}

std::vector<cv::Mat> aggregatedVolume(const CostVolumeJob& job, cv::Size imageSize) {
  const cv::Rect area = jobArea(job, imageSize);
  const cv::Rect inArea = job.box - area.tl();
  std::vector<cv::Mat> volume;
  volume.reserve(static_cast<std::size_t>(std::max(0, job.range.count())));
  cv::Mat cost, aggregated, column;
  for (int d = job.range.first; d < job.range.last; ++d) {
    computeSlice(job, area, d, cost, column);
    if (job.aggregate) job.aggregate(cost, inArea, aggregated);
    volume.push_back((job.aggregate ? aggregated : cost(inArea)).clone());
  }
  return volume;
}

}  // namespace orchard::stereo::detail
