// LO: scanline dynamic programming with an occlusion cost, in the spirit of
// Bobick & Intille, "Large occlusion stereo", IJCV 1999 (the paper's ref.
// [25]). What is implemented:
//  * Matching cost: the FW cost (mean |dB|, |dG|, |dR| in [0, 1]) averaged
//    over a small square window (5 x 5), i.e. B&I's windowed disparity-space
//    image (DSI).
//  * Each row independently: the cheapest monotonic path through the
//    left-pixel x right-pixel grid (ordering constraint). A step matches
//    left pixel i with right pixel i - d (cost: the DSI), or leaves a left or
//    a right pixel unmatched (cost: the occlusion penalty). In DSI terms a
//    disparity increase costs one penalty per unmatched right pixel and a
//    decrease one per unmatched left pixel: occlusions are priced by their
//    width, as in B&I, and no smoothness term is added.
//  * Unmatched (occluded) left pixels get the background disparity of their
//    row (the smaller of their matched neighbours), or stay without one.
// Not implemented: B&I's ground control points and their restriction of
// occlusion boundaries to intensity edges. Rows are solved independently,
// so the result shows DP's typical horizontal streaks (the paper's Fig. 4).
#include <cmath>
#include <limits>
#include <vector>

#include "stereo/matchers/cost_volume.h"
#include "stereo/matchers/disparity_refinement.h"
#include "stereo/matchers/fast_filters.h"

namespace orchard::stereo::detail {
namespace {

constexpr const char* kWindow = "lo_window";
constexpr const char* kOcclusion = "lo_occlusion";
constexpr const char* kFill = "lo_fill";

enum Move : uchar { kMatch = 0, kLeftOccluded = 1, kRightOccluded = 2 };

// One row. cost[k] is row `y` of slice k (box columns). Writes disparities
// (NaN for unmatched left pixels) into `out` (box columns).
void solveRow(const std::vector<cv::Mat>& cost, int y, int first, float occlusion, float* out) {
  const int nd = static_cast<int>(cost.size());
  const int w = cost.front().cols;
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> prev(static_cast<std::size_t>(nd), 0.f), cur(static_cast<std::size_t>(nd));
  std::vector<uchar> moves(static_cast<std::size_t>(w) * nd);
  for (int i = 0; i < w; ++i) {
    uchar* mv = moves.data() + static_cast<std::size_t>(i) * nd;
    // Descending k: the right-occlusion step comes from (i, k + 1).
    for (int k = nd - 1; k >= 0; --k) {
      float best = prev[static_cast<std::size_t>(k)] + cost[static_cast<std::size_t>(k)].ptr<float>(y)[i];
      uchar move = kMatch;
      if (k > 0 && prev[static_cast<std::size_t>(k - 1)] + occlusion < best)
        best = prev[static_cast<std::size_t>(k - 1)] + occlusion, move = kLeftOccluded;
      if (k + 1 < nd && cur[static_cast<std::size_t>(k + 1)] + occlusion < best)
        best = cur[static_cast<std::size_t>(k + 1)] + occlusion, move = kRightOccluded;
      cur[static_cast<std::size_t>(k)] = best;
      mv[k] = move;
    }
    prev.swap(cur);
    cur.assign(static_cast<std::size_t>(nd), inf);
  }
  // Free end: the cheapest state after the last column.
  int k = 0;
  for (int q = 1; q < nd; ++q)
    if (prev[static_cast<std::size_t>(q)] < prev[static_cast<std::size_t>(k)]) k = q;
  for (int i = w - 1; i >= 0;) {
    const uchar move = moves[static_cast<std::size_t>(i) * nd + k];
    if (move == kRightOccluded) {
      ++k;  // same left pixel, one right pixel back
    } else if (move == kMatch) {
      out[i] = static_cast<float>(first + k);
      --i;
    } else {
      out[i] = std::numeric_limits<float>::quiet_NaN();
      --i, --k;
    }
  }
}

cv::Mat scanlineOnBox(const MatchInput& in, const cv::Rect& box, int window, float occlusion) {
  const cv::Size size = in.reference.size();
  CostVolumeJob job;
  job.box = box;
  job.margin = window / 2;
  job.range = disparityRange(in);
  cv::Mat out = nanImage(box.size());
  if (job.range.count() <= 0) return out;
  const Band band = makeBand(in.reference, in.target, jobArea(job, size), job.range, 0, CV_32FC3, unitFloat);
  job.pixelCost = [&](int d, const cv::Rect& cols, cv::Mat& o) {
    meanAbsDiff(band.referenceAt(cols), band.targetAt(cols, d), 0, o);
  };
  if (window > 1)
    job.aggregate = [&](const cv::Mat& cost, const cv::Rect& inArea, cv::Mat& o) {
      boxMean(cost, window / 2, inArea, o);
    };
  const std::vector<cv::Mat> volume = aggregatedVolume(job, size);
  for (int y = 0; y < box.height; ++y) solveRow(volume, y, job.range.first, occlusion, out.ptr<float>(y));
  return out;
}

cv::Mat matchScanline(const MatchInput& in, const ParamSet& p) {
  const int window = oddWindow(p, kWindow);
  const float occlusion = static_cast<float>(p.real(kOcclusion));
  const Region region = outputRegion(in);
  cv::Mat d = assembleBoxes(region, window / 2, in.reference.size(), [&](const cv::Rect& box) {
    return scanlineOnBox(in, box, window, occlusion);
  });
  if (p.flag(kFill) && !region.box.empty()) fillFromBackground(d, region.mask, region.box);
  return d;
}

}  // namespace

MatcherInfo scanlineDpMatcher() {
  MatcherInfo m;
  m.id = "lo";
  m.label = "LO: scanline dynamic programming with occlusion cost";
  m.source = "After Bobick & Intille, Large occlusion stereo, IJCV 1999 (no ground control points)";
  m.inPaper = true;
  ParamSpec window = ParamSpec::integer(kWindow, "Cost window", 5, 1, 31, "px",
                                        "Side of the square window the pixel cost is averaged over before the "
                                        "dynamic programming (odd; 1: single pixels).");
  window.step = 2;
  m.params = {
      window,
      ParamSpec::real(kOcclusion, "Occlusion cost", 0.05, 0.001, 1, 0.005, "(intensity in [0,1])",
                      "Cost of leaving one pixel unmatched, in the units of the matching cost (mean absolute "
                      "difference of B, G, R in [0, 1]). Higher: fewer, larger occlusions; smoother rows."),
      ParamSpec::boolean(kFill, "Fill occlusions", true,
                         "Give occluded pixels the background disparity of their row (the smaller of their "
                         "matched neighbours). Off: they have no disparity."),
  };
  m.leftReference = matchScanline;
  return m;
}

}  // namespace orchard::stereo::detail
