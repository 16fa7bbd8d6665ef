// SB: segment-based support (Gerrits & Bekaert, "Local stereo matching with
// segmentation-based outlier rejection", CRV 2006), the paper's ref. [17].
// What is implemented (our reading; the original's parameters are not
// available to us):
//  1. Colour segmentation of each image: mean-shift filtering
//     (cv::pyrMeanShiftFiltering, spatial radius 10, colour radius 10),
//     regions grown over 4-neighbours whose filtered colours differ by at
//     most 2 levels per channel, regions under 20 px merged into their
//     nearest large neighbour (EDISON's minimum region) -- or, as an option,
//     Felzenszwalb's graph segmentation (cv::ximgproc::segmentation).
//  2. Support window 21 x 21 in the reference only: weight 1 for pixels of
//     the centre pixel's segment, a small weight (0.1) for the others, so a
//     window straddling a depth edge is dominated by the centre's surface.
//     Truncated AD cost (T = 40, sum over B, G, R), WTA.
//  3. Outlier rejection: left-right check against the right image's map
//     made the same way, then each rejected pixel takes the median of the
//     accepted disparities of its segment within its window (segments as
//     surfaces of slowly varying disparity); without any, the row's
//     background.
// Deviations: the original's exact rejection and filling step is not known
// to us; the windowed segment median stands for it. Window size and outside
// weight are our choices (Middlebury cones: 7.9 % with them).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>
#include <unordered_map>
#include <vector>

#include "stereo/matchers/disparity_refinement.h"
#include "stereo/matchers/support_weights.h"

namespace orchard::stereo::detail {
namespace {

constexpr const char* kWindow = "sb_window";
constexpr const char* kOutside = "sb_outside_weight";
constexpr const char* kTruncation = "sb_truncation";
constexpr const char* kSegmentation = "sb_segmentation";
constexpr const char* kSpatial = "sb_meanshift_spatial";
constexpr const char* kColour = "sb_meanshift_colour";
constexpr const char* kGraphK = "sb_graph_k";
constexpr const char* kLrCheck = "sb_lr_check";
const int kMinRegion = 20;  // px, EDISON's usual minimum region (also graph segmentation's min size)

ParamSpecList specs() {
  ParamSpec window = ParamSpec::integer(kWindow, "Window size", 21, 3, 71, "px",
                                        "Side of the support window (odd); work grows with its square.");
  window.step = 2;
  return {
      window,
      ParamSpec::real(kOutside, "Weight outside the segment", 0.1, 0, 1, 0.01, "weight",
                      "Support weight of window pixels outside the centre pixel's segment (inside: 1). "
                      "0 restricts the window to the segment; 1 is a plain square window."),
      ParamSpec::real(kTruncation, "T - cost truncation", 40, 1, 765, 1, "grey levels",
                      "Truncation of the absolute difference summed over B, G, R."),
      ParamSpec::choice(kSegmentation, "Segmentation", {"mean_shift", "graph"}, 0,
                        "mean_shift: mean-shift filtering then regions of equal filtered colour (as Gerrits & "
                        "Bekaert); graph: Felzenszwalb & Huttenlocher's graph segmentation."),
      ParamSpec::real(kSpatial, "Mean-shift spatial radius", 10, 1, 50, 1, "px",
                      "Spatial window radius of the mean-shift filter."),
      ParamSpec::real(kColour, "Mean-shift colour radius", 10, 1, 100, 1, "grey levels",
                      "Colour window radius of the mean-shift filter: larger merges more colours per segment."),
      ParamSpec::real(kGraphK, "Graph segmentation k", 300, 10, 5000, 10, "colour distance",
                      "Felzenszwalb's k (larger: larger segments); graph segmentation only."),
      ParamSpec::boolean(kLrCheck, "Left-right check + segment fill", true,
                         "Compute the other image's map too, reject inconsistent pixels and refill them from "
                         "their segment's accepted disparities. Doubles the work."),
  };
}

// Regions of 4-connected pixels whose colours differ by at most `tolerance`
// per channel between neighbours (the flood fill of the mean-shift sample).
cv::Mat growRegions(const cv::Mat& bgr, int tolerance) {
  cv::Mat labels(bgr.size(), CV_32S, cv::Scalar(-1));
  std::vector<cv::Point> stack;
  int next = 0;
  const auto close = [&](const cv::Point& a, const cv::Point& b) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(a), q = bgr.at<cv::Vec3b>(b);
    return std::abs(p[0] - q[0]) <= tolerance && std::abs(p[1] - q[1]) <= tolerance &&
           std::abs(p[2] - q[2]) <= tolerance;
  };
  const cv::Point steps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      if (labels.at<int>(y, x) >= 0) continue;
      labels.at<int>(y, x) = next;
      stack.assign(1, cv::Point(x, y));
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        for (const cv::Point& s : steps) {
          const cv::Point q = p + s;
          if (q.x < 0 || q.y < 0 || q.x >= bgr.cols || q.y >= bgr.rows || labels.at<int>(q) >= 0) continue;
          if (!close(p, q)) continue;
          labels.at<int>(q) = next;
          stack.push_back(q);
        }
      }
      ++next;
    }
  return labels;
}

// Regions smaller than `minSize` pixels join the nearest large region (a
// breadth-first flood from the large ones), like EDISON's minimum region.
void absorbSmallRegions(cv::Mat& labels, int minSize) {
  std::unordered_map<int, int> size;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) ++size[labels.at<int>(y, x)];
  std::vector<cv::Point> frontier, next;
  cv::Mat done(labels.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (size[labels.at<int>(y, x)] >= minSize) {
        done.at<uchar>(y, x) = 1;
        frontier.emplace_back(x, y);
      }
  if (frontier.empty()) return;  // nothing large: keep the fine regions
  const cv::Point steps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!frontier.empty()) {
    next.clear();
    for (const cv::Point& p : frontier)
      for (const cv::Point& s : steps) {
        const cv::Point q = p + s;
        if (q.x < 0 || q.y < 0 || q.x >= labels.cols || q.y >= labels.rows || done.at<uchar>(q)) continue;
        done.at<uchar>(q) = 1;
        labels.at<int>(q) = labels.at<int>(p);
        next.push_back(q);
      }
    frontier.swap(next);
  }
}

cv::Mat segment(const cv::Mat& bgr, const ParamSet& p) {
  if (p.choice(kSegmentation) == "graph") {
    cv::Ptr<cv::ximgproc::segmentation::GraphSegmentation> g =
        cv::ximgproc::segmentation::createGraphSegmentation(0.5, static_cast<float>(p.real(kGraphK)), kMinRegion);
    cv::Mat labels;
    g->processImage(bgr, labels);
    return labels;
  }
  cv::Mat filtered;
  cv::pyrMeanShiftFiltering(bgr, filtered, p.real(kSpatial), p.real(kColour), 1);
  cv::Mat labels = growRegions(filtered, 2);
  absorbSmallRegions(labels, kMinRegion);
  return labels;
}

class SegmentWeights : public SupportWeights {
 public:
  SegmentWeights(const cv::Mat& labels, int radius, float outside) : r_(radius), outside_(outside) {
    // Outside the image: label -1, weight 0.
    cv::copyMakeBorder(labels, labels_, r_, r_, r_, r_, cv::BORDER_CONSTANT, cv::Scalar(-1));
  }
  void reference(int dy, int dx, const cv::Rect& px, cv::Mat& out) const override {
    out.create(px.size(), CV_32F);
    for (int row = 0; row < px.height; ++row) {
      const int* l = labels_.ptr<int>(px.y + r_ + row) + px.x + r_;
      const int* q = labels_.ptr<int>(px.y + r_ + row + dy) + px.x + r_ + dx;
      float* o = out.ptr<float>(row);
      for (int i = 0; i < px.width; ++i) o[i] = q[i] < 0 ? 0.f : q[i] == l[i] ? 1.f : outside_;
    }
  }
  bool usesTarget() const override { return false; }
  void target(int, int, const cv::Rect&, cv::Mat&) const override {}

 private:
  int r_;
  float outside_;
  cv::Mat labels_;
};

// Labels of `in.reference` around its mask (the window's reach); -1 elsewhere.
cv::Mat segmentAroundMask(const MatchInput& in, const ParamSet& p) {
  const Region region = outputRegion(in);
  cv::Mat labels(in.reference.size(), CV_32S, cv::Scalar(-1));
  if (region.box.empty()) return labels;
  const cv::Rect crop = grow(region.box, oddWindow(p, kWindow) / 2, in.reference.size());
  segment(in.reference(crop), p).copyTo(labels(crop));
  return labels;
}

cv::Mat matchWithSegments(const MatchInput& in, const cv::Mat& labels, const ParamSet& p) {
  SupportJob job;
  job.radius = oddWindow(p, kWindow) / 2;
  job.truncation = static_cast<float>(p.real(kTruncation));
  const SegmentWeights w(labels, job.radius, static_cast<float>(p.real(kOutside)));
  return supportWeightMatch(in, w, job);
}

// Each rejected pixel takes the median of the accepted disparities of its
// own segment within its support window: the same pixels that supported it,
// minus the outliers. Segments can be large and span depths, so the median
// stays local.
void fillFromSegments(cv::Mat& d, const cv::Mat& rejected, const cv::Mat& labels, int radius) {
  const cv::Mat accepted = d.clone();
  std::vector<float> values;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      if (!rejected.at<uchar>(y, x)) continue;
      const int label = labels.at<int>(y, x);
      values.clear();
      for (int v = std::max(0, y - radius); v <= std::min(d.rows - 1, y + radius); ++v)
        for (int u = std::max(0, x - radius); u <= std::min(d.cols - 1, x + radius); ++u) {
          const float a = accepted.at<float>(v, u);
          if (std::isfinite(a) && labels.at<int>(v, u) == label) values.push_back(a);
        }
      if (values.empty()) continue;  // left to the background fill
      auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
      std::nth_element(values.begin(), mid, values.end());
      d.at<float>(y, x) = *mid;
    }
}

cv::Mat matchSegments(const MatchInput& in, const ParamSet& p) {
  const cv::Mat labels = segmentAroundMask(in, p);
  cv::Mat left = matchWithSegments(in, labels, p);
  if (!p.flag(kLrCheck)) return left;
  // The right image's map where the left one points (as gf does).
  const int w = left.cols;
  MatchInput mirrored;
  mirrored.minDisparity = in.minDisparity;
  mirrored.numDisparities = in.numDisparities;
  cv::flip(in.target, mirrored.reference, 1);
  cv::flip(in.reference, mirrored.target, 1);
  mirrored.referenceMask = cv::Mat(left.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < left.rows; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = left.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      const int xr = x - static_cast<int>(std::lround(d));
      if (xr >= 0 && xr < w) mirrored.referenceMask.at<uchar>(y, w - 1 - xr) = 255;
    }
  // As gf: between two segments, matches outside the target's segment are
  // rejected without computing the right map there.
  if (!in.referenceMask.empty() && !in.targetMask.empty()) {
    cv::Mat targetMirrored;
    cv::flip(in.targetMask != 0, targetMirrored, 1);
    mirrored.referenceMask &= targetMirrored;
  }
  cv::Mat right = matchWithSegments(mirrored, segmentAroundMask(mirrored, p), p);
  cv::flip(right, right, 1);
  const cv::Mat rejected = leftRightCheck(left, right, 0.5f);
  fillFromSegments(left, rejected, labels, oddWindow(p, kWindow) / 2);
  const Region region = outputRegion(in);
  fillFromBackground(left, region.mask, region.box);
  return left;
}

}  // namespace

MatcherInfo segmentSupportMatcher() {
  MatcherInfo m;
  m.id = "sb";
  m.label = "SB: segment-based support windows + segment outlier rejection";
  m.source = "Gerrits & Bekaert, Local stereo matching with segmentation-based outlier rejection, CRV 2006; "
             "cv::pyrMeanShiftFiltering / cv::ximgproc::segmentation";
  m.inPaper = true;
  m.params = specs();
  m.leftReference = matchSegments;
  return m;
}

}  // namespace orchard::stereo::detail
