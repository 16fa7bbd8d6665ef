#pragma once
// Scoring apple detections as the paper's section 2.4 defines it:
//   TPR = correctly detected apples / apples in the scene (ground truth),
//   FPR = wrongly detected apple clusters / apples in the scene (ground truth),
//   mean and corrected (n-1) standard deviation of Δx, Δy, Δz = detected -
//   truth and of Δd = detected diameter - caliper diameter (paper's Δtd),
// split by visibility (fully / partially visible) where it is known.
//
// Matching is one-to-one and greedy by cost, ties by (detection, truth):
//   * a truth whose centre is known matches a detection whose centre is within
//     matchRadius (cost = distance / matchRadius);
//   * a truth whose centre is only an estimate (centreKnown = false) and that
//     has an image box matches a detection whose pixel (u, v) lies in the box
//     (cost = pixel distance from the box centre / half the box diagonal);
//     without a box its estimated centre is used as above. Δx, Δy, Δz are
//     scored only against known centres.
// Truths of an ignored kind (reference balls by default) take part in the
// matching so that a detection of them is neither a true nor a false positive.
// When the truth is not exhaustive (exhaustiveTruth = false: only some fruits
// were labelled, as in the GRAP recordings), an unmatched detection may be an
// unlabelled apple: it is counted as "unlabelled", not as a false positive, and
// FPR is undefined.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "annotation/apple_truth.h"

namespace orchard::apples {

struct DetectedApple {
  Eigen::Vector3d centre{0, 0, 0};  // m, camera frame
  double diameter = 0;              // m
  double u = 0, v = 0;              // pixel; NaN when unknown
};

struct AppleEvalOptions {
  double matchRadius = 0.04;  // m (about half an apple)
  bool exhaustiveTruth = true;
  std::vector<std::string> ignoredKinds{"ball"};
};

// Counts and errors of one visibility group (or of all: name "All").
struct AppleGroupStats {
  std::string name;  // "Fully visible", "Partially visible", "Unknown visibility", "All"
  int truths = 0;
  int truePositives = 0;  // matched truths
  std::vector<double> dx, dy, dz, dd;  // m, detected - truth
  double tpr() const;     // NaN without truths
};

struct AppleMatch {
  int detection = -1, truth = -1;
  double cost = 0;
};

struct AppleEvaluation {
  std::vector<AppleGroupStats> groups;  // Full, Partial, Unknown, then All
  int detections = 0;
  int falsePositives = 0;   // unmatched detections (exhaustive truth only)
  int unlabelled = 0;       // unmatched detections when the truth is not exhaustive
  int ignored = 0;          // detections matched to truths of an ignored kind
  bool fprDefined = true;   // false once any frame's truth was not exhaustive
  int frames = 0;
  std::vector<AppleMatch> matches;  // this frame's (cleared by accumulate)
  std::vector<int> falsePositiveIndices, missed;

  const AppleGroupStats& all() const { return groups.back(); }
  double fpr() const;  // falsePositives / truths in "All"; NaN when undefined
  // Adds another frame's counts and errors; the index lists are cleared.
  void accumulate(const AppleEvaluation& other);
};

double mean(const std::vector<double>& v);             // NaN when empty
double correctedStd(const std::vector<double>& v);     // NaN below 2 values

// Throws orchard::Error on non-finite truth or detection values or options.
AppleEvaluation evaluateApples(const std::vector<DetectedApple>& detections, const AppleTruthList& truth,
                               const AppleEvalOptions& options = {});

// Table 1/2 layout (truths, TP (TPR), FP (FPR) per visibility group) and
// Table 3 layout (μ and s of Δx, Δy, Δz, Δd in mm per group).
std::string appleEvaluationMarkdown(const AppleEvaluation& e, const std::string& title);
// One row per group: group,truths,true_positives,tpr,dx_mean_mm,dx_std_mm,...,dd_std_mm,
// n_position,n_diameter, then detections,false_positives,unlabelled,fpr on every row.
std::string appleEvaluationCsv(const AppleEvaluation& e);
std::string appleEvaluationJson(const AppleEvaluation& e);  // pretty JSON text, null for NaN

}  // namespace orchard::apples
