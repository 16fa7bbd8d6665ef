#include "stereo/matchers/cost_volume.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

cv::Mat winnerTakesAll(const CostVolumeJob& job, cv::Size imageSize) {
  cv::Mat disparity = nanImage(job.box.size());
  cv::Mat best = scratch(Scratch::kBest, job.box.height, job.box.width, CV_32F);
  best.setTo(std::numeric_limits<float>::infinity());
  const cv::Rect area = jobArea(job, imageSize);
  const cv::Rect inArea = job.box - area.tl();
  cv::Mat cost = scratch(Scratch::kCost, area.height, area.width, CV_32F);
  cv::Mat aggregated = scratch(Scratch::kAggregated, job.box.height, job.box.width, CV_32F);
  cv::Mat column = scratch(Scratch::kColumn, area.height, 1, CV_32F);
  for (int d = job.range.first; d < job.range.last; ++d) {
    computeSlice(job, area, d, cost, column);
    if (job.aggregate) job.aggregate(cost, inArea, aggregated);
    const cv::Mat slice = job.aggregate ? aggregated : cost(inArea);
    for (int y = 0; y < job.box.height; ++y) {
      const float* c = slice.ptr<float>(y);
      float* b = best.ptr<float>(y);
      float* out = disparity.ptr<float>(y);
      for (int x = 0; x < job.box.width; ++x)
        if (c[x] < b[x]) {  // strict: a tie keeps the smaller disparity
          b[x] = c[x];
          out[x] = static_cast<float>(d);
        }
    }
  }
  return disparity;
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
