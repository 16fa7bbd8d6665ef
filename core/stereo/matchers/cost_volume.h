#pragma once
// Private to core/stereo/matchers: the cost-volume core of the local matchers
// (fw, sw, gf, lo). One slice of the volume per disparity, computed only on
// the mask's bounding box grown by the aggregation reach, so a trunk of 10 %
// of the image costs about 10 % of the full-image time. Slices are computed
// one after the other into reused buffers: memory is a few slices, not the
// volume, and no slice allocates.
//
// Image-border convention, shared by every own matcher: where the target
// pixel x - d falls left of the image, the pixel cost of column x is the one
// of the first column where it is defined (x = d): "the cost replicates the
// first valid column", as in the spec's validation runs.
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {

// The parts of both images a job on one area reads, converted once (float
// BGR, gradients, ...): the area's rows; for the reference its columns, for
// the target the columns x - d they pair with over the disparity range; both
// with `context` extra columns each side for neighbourhood operations.
struct Band {
  cv::Mat reference, target;
  int y0 = 0, referenceX0 = 0, targetX0 = 0;  // image coordinates of the top-left pixels
  // The reference over `cols` (image coordinates) and the target pixels that
  // pair with them at disparity d (x - d).
  cv::Mat referenceAt(const cv::Rect& cols) const;
  cv::Mat targetAt(const cv::Rect& cols, int d) const;
};
// `convert(src, dst)` writes an image of `type` into dst (a reused buffer).
using Conversion = std::function<void(const cv::Mat& src, cv::Mat& dst)>;
Band makeBand(const cv::Mat& reference, const cv::Mat& target, const cv::Rect& area,
              const DisparityRange& range, int context, int type, const Conversion& convert);
// The same crops of two other images derived from the band's (e.g. gradients).
Band derivedBand(const Band& band, int type, const Conversion& derive);
// CV_8UC3 -> CV_32FC3 in [0, 1], the usual conversion.
void unitFloat(const cv::Mat& bgr8, cv::Mat& out);

// Mean absolute difference over the channels of two float images of the same
// size (1 or 3 channels), truncated at `cap` (<= 0: none), into `out`
// (CV_32F, written in place when it already has the size).
void meanAbsDiff(const cv::Mat& a, const cv::Mat& b, float cap, cv::Mat& out);

struct CostVolumeJob {
  cv::Rect box;       // reference pixels whose disparity is wanted
  int margin = 0;     // how far aggregation reaches beyond a pixel
  DisparityRange range;
  // Pixel cost of disparity d on `cols` (image coordinates, every column has
  // its target pixel) into `out`, a CV_32F view of the slice: write in place.
  std::function<void(int d, const cv::Rect& cols, cv::Mat& out)> pixelCost;
  // Aggregation of one slice: `cost` has the area's size, `out` the box's
  // (at `inArea`, the box's place in the area). Empty: none. `out`
  // persists between calls: reuse it.
  std::function<void(const cv::Mat& cost, const cv::Rect& inArea, cv::Mat& out)> aggregate;
  // The closures may run on several threads at once, each on disparities of
  // its own, reading shared state only: the slices are then computed in
  // parallel (orchard::parallelFor, workerThreads() threads). The result is
  // the same as one thread's.
  bool parallel = false;
};

// The area a job computes on: its box grown by its margin, clipped.
cv::Rect jobArea(const CostVolumeJob& job, cv::Size imageSize);

// The target image's winners read from the reference's volume: target pixel
// (x - d, y) takes the d whose aggregated cost at reference pixel (x, y) is
// least, over the reference pixels the jobs computed -- the consistency map
// of SGM (Hirschmueller, PAMI 2008, "disparity computation": D_m from the
// same costs along the epipolar line), which costs no second volume.
// Image-size, accumulated over every job given it (a region's boxes).
struct TargetWinners {
  explicit TargetWinners(cv::Size imageSize);
  cv::Mat cost;       // CV_32F, +inf where no reference pixel reached
  cv::Mat disparity;  // CV_32F, NaN where none
  // Reference pixels that may be a target pixel's match (CV_8U, image
  // size): empty = every pixel of the jobs' boxes.
  cv::Mat candidates;
};

// Winner-takes-all over the aggregated slices: CV_32F of the box's size,
// integer disparities (NaN where no disparity could be tried). Ties go to
// the smaller disparity. With `target`, also the target image's winners.
cv::Mat winnerTakesAll(const CostVolumeJob& job, cv::Size imageSize, TargetWinners* target = nullptr);

// The aggregated slices cropped to the box, one per disparity of the range
// (for the matchers that optimise over the volume, like lo).
std::vector<cv::Mat> aggregatedVolume(const CostVolumeJob& job, cv::Size imageSize);

}  // namespace orchard::stereo::detail
