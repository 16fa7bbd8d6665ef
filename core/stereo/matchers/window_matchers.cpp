// FW and SW, the two square-window matchers of Table III.
//  * FW: SAD over a fixed square window centred on the pixel, WTA. The cost
//    is the mean absolute difference over B, G, R in [0, 1] (the spec's
//    validation runs), box-filtered: the mean over the window ranks
//    disparities exactly as the sum does.
//  * SW (shiftable windows, ref. [24] of the paper): the same box-aggregated
//    cost, then the minimum over every window placement that contains the
//    pixel -- a min filter of the same size (cv::erode) on each slice. It
//    helps at depth edges, where the centred window straddles two surfaces
//    but a shifted one does not.

#include "stereo/matchers/cost_volume.h"
#include "stereo/matchers/fast_filters.h"

namespace orchard::stereo::detail {
namespace {

ParamSpec windowSpec(const std::string& key, const std::string& help) {
  ParamSpec s = ParamSpec::integer(key, "Window size", 9, 1, 101, "px", help);
  s.step = 2;  // odd sizes only
  return s;
}

cv::Mat squareWindowsOnBox(const MatchInput& in, const cv::Rect& box, int window, bool shiftable) {
  const int r = window / 2;
  CostVolumeJob job;
  job.box = box;
  // SW's min filter looks r further for window centres, each of which sums r around it.
  job.margin = shiftable ? 2 * r : r;
  job.range = disparityRange(in);
  const cv::Size size = in.reference.size();
  const Band band = makeBand(in.reference, in.target, jobArea(job, size), job.range, 0, CV_32FC3, unitFloat);
  job.pixelCost = [&](int d, const cv::Rect& cols, cv::Mat& out) {
    meanAbsDiff(band.referenceAt(cols), band.targetAt(cols, d), 0, out);
  };
  const cv::Rect area = jobArea(job, size);
  // SW's window sums are needed r beyond the box, for the min filter.
  const cv::Rect centres = grow(box, r, size) - area.tl();
  cv::Mat summed = shiftable ? scratch(Scratch::kSummed, centres.height, centres.width, CV_32F) : cv::Mat();
  job.aggregate = [&](const cv::Mat& cost, const cv::Rect& inArea, cv::Mat& out) {
    // As cv::boxFilter (reflected borders) and cv::erode (placements leaving
    // the image are not candidates), computed on the box only.
    if (!shiftable) {
      boxMean(cost, r, inArea, out);
      return;
    }
    boxMean(cost, r, centres, summed);
    minFilter(summed, r, inArea - centres.tl(), out);
  };
  return winnerTakesAll(job, size);
}

cv::Mat matchSquareWindows(const MatchInput& in, int window, bool shiftable) {
  const Region region = outputRegion(in);
  const int margin = shiftable ? 2 * (window / 2) : window / 2;
  return assembleBoxes(region, margin, in.reference.size(), [&](const cv::Rect& box) {
    return squareWindowsOnBox(in, box, window, shiftable);
  });
}

}  // namespace

MatcherInfo fixedWindowMatcher() {
  MatcherInfo m;
  m.id = "fw";
  m.label = "FW: fixed window, SAD + WTA";
  m.source = "Square-window SAD with winner-takes-all (Scharstein & Szeliski IJCV 2002 taxonomy); cv::boxFilter";
  m.inPaper = true;
  const std::string key = "fw_window";
  m.params = {windowSpec(key, "Side of the square window over which absolute differences are summed "
                              "(odd). 9 is the spec's validation setting.")};
  m.leftReference = [key](const MatchInput& in, const ParamSet& p) {
    return matchSquareWindows(in, oddWindow(p, key), false);
  };
  return m;
}

MatcherInfo shiftableWindowMatcher() {
  MatcherInfo m;
  m.id = "sw";
  m.label = "SW: shiftable windows, SAD + WTA";
  m.source = "Shiftable windows (Bobick & Intille 1999; Scharstein & Szeliski 2002): box-filtered SAD, "
             "then a min filter of the same size (cv::erode)";
  m.inPaper = true;
  const std::string key = "sw_window";
  m.params = {windowSpec(key, "Side of the square window (odd). Every placement of it that contains the "
                              "pixel is tried and the best one kept. 9 is the spec's validation setting.")};
  m.leftReference = [key](const MatchInput& in, const ParamSet& p) {
    return matchSquareWindows(in, oddWindow(p, key), true);
  };
  return m;
}

}  // namespace orchard::stereo::detail
