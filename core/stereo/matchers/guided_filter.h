#pragma once
// Private to core/stereo/matchers: the colour guided filter (He, Sun & Tang,
// "Guided image filtering", ECCV 2010 / TPAMI 2013) for filtering many
// slices with one guide, as cost-volume filtering does: He et al.'s
// algorithm (box windows of side 2r + 1, eps added to the guide's
// covariance, borders reflected as cv::boxFilter does; a test checks it
// against a direct implementation), with the guide's statistics computed
// once per guide and two 4-channel box means per slice on reused buffers.
//
// Why not cv::ximgproc::guidedFilter: with a 3-channel guide, OpenCV 4.6's
// differs from He et al.'s formula by up to 0.14 on a [0, 1] signal (grey
// guides agree; cf. opencv_contrib issue #760), and it allocates ~20 images
// per call, which dominated the time of a trunk's volume. On Middlebury
// cones the exact filter gives GF 4.1 % bad pixels instead of 5.8 % (no
// post-processing).
#include <opencv2/core.hpp>
#include <vector>

namespace orchard::stereo::detail {

// Its buffers are per-thread scratch (fast_filters.h). The guide's
// statistics are made once by the constructing thread and only read after;
// filter() keeps its per-slice buffers on the calling thread, so several
// threads may filter slices with one object at once (a cost volume's
// disparities in parallel), as long as the constructing thread builds no
// other filter meanwhile.
class ColourGuidedFilter {
 public:
  // guide: CV_32FC3 (intensities in [0, 1] for the usual eps). `out`: the
  // part of the guide's area where results are wanted (default: all).
  // subsample s > 1: He & Sun's fast guided filter ("Fast guided filter",
  // arXiv 1505.00996, 2015): the linear coefficients are fitted on s x s
  // block means of guide and input with radius r / s, their window means
  // interpolated bilinearly back to full resolution and applied to the full
  // guide -- about s^2 less work per slice, edges still the full guide's.
  // `origin`: the guide's top-left pixel in the image it was cut from; the
  // blocks follow the image's grid, so that a crop with margin enough gives
  // the full image's values.
  ColourGuidedFilter(const cv::Mat& guide, int radius, double eps, cv::Rect out = cv::Rect(), int subsample = 1,
                     cv::Point origin = cv::Point());
  // How far beyond a pixel its output reads the input (with subsampling:
  // the two grid windows, the interpolation and a partial block).
  static int reach(int radius, int subsample);
  // p: CV_32F of the guide's size; q receives the filtered slice on `out`.
  // Each stage is computed only where the next needs it: the window means
  // within r of `out`, the final means on `out` -- for those pixels, exactly
  // the result of filtering the whole guide.
  void filter(const cv::Mat& p, cv::Mat& q) const;

 private:
  // The window means of the coefficients on cells_, interpolated to out_.
  void upsample(const cv::Mat& cells, cv::Mat& out) const;

  cv::Mat guide_;     // CV_32FC4: [1, B, G, R], full resolution
  cv::Mat grid_;      // the same on the grid the coefficients are fitted on (guide_ itself, or block means)
  cv::Mat meanI_;     // CV_32FC4 on mid_: [0, mean B, mean G, mean R]
  // (cov(I) + eps U)^-1 on mid_, its 6 distinct entries as two CV_32FC4:
  // [i00, i01, i02, i11] and [i12, i22, 0, 0].
  cv::Mat inverseA_, inverseB_;
  int radius_, subsample_;  // radius on the grid
  cv::Point phase_;         // the guide's (0, 0) within its block
  struct ColumnTap {
    int k, next;  // cells of cells_ either side
    float f;      // weight of `next`
  };
  std::vector<ColumnTap> columns_;  // one per column of out_ (subsampling only)
  cv::Rect out_;            // in guide coordinates
  cv::Rect cells_, mid_;    // on the grid: the cells out_ reads (out_ when s = 1), and them grown by r
};

}  // namespace orchard::stereo::detail
