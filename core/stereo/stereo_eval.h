#pragma once
// Scoring a stereo frame, laid out like ISCC 2019's tables: Table I (image
// quality of I_s against the cut-out), Table II (pixel classes of the mask),
// Table III (bad-pixel error of the disparity, Eq. 12) and Table IV
// (overlap), each a mean of per-image values per group (left = I_s^(1),
// right = I_s^(2)), as the paper averages. Dense disparity truth (Middlebury,
// KITTI) adds the full-image bad-pixel rates and KITTI's D1.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "framework/pipeline.h"
#include "stereo/disparity_metrics.h"
#include "stereo/stereo_input.h"
#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

struct StereoFrame;

// One image of one frame (side 0 = left, 1 = right).
struct StereoImageScore {
  std::string frame;
  int side = 0;
  std::optional<MaskConfusion> confusion;  // Table II (with a truth mask)
  std::optional<Overlap> overlap;          // Table IV
  // Table I (with a cut-out); NaN otherwise.
  double ssim = std::numeric_limits<double>::quiet_NaN(), cwSsim = ssim, ncc = ssim, psnr = ssim;
  // Table III (trunk-only truth, delta): over all pixels, on the trunk, the
  // median's error (signed, px).
  double badAll = ssim, badTrunk = ssim, medianError = ssim;
  // Dense truth: Middlebury bad pixels at delta 1 and 2 (holes bad) and D1,
  // non-occluded and all.
  std::optional<BadPixels> bad1Nonocc, bad1All, bad2Nonocc, bad2All, d1Nonocc, d1All;
};

struct StereoEvaluation {
  std::string matcher;
  double delta = 1;
  std::vector<StereoImageScore> images;
  void accumulate(const StereoEvaluation& other);
  // Means over the images of a side (0, 1) or both (-1) of one score; NaN
  // when none has it. `get` returns NaN for an image without the score.
  double mean(int side, double (*get)(const StereoImageScore&)) const;
  int count(int side, double (*get)(const StereoImageScore&)) const;
};

struct StereoEvalOptions {
  double delta = 1;  // Eq. 12's tolerance, px
};
StereoEvaluation evaluateStereo(const StereoFrame& frame, const StereoTruthImages& truth,
                                const StereoEvalOptions& options = {});

std::string stereoEvaluationMarkdown(const StereoEvaluation& e, const std::string& title);
std::string stereoEvaluationCsv(const StereoEvaluation& e);  // one row per image, then the group means
nlohmann::json stereoEvaluationJson(const StereoEvaluation& e);

}  // namespace orchard::stereo
