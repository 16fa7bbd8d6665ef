#pragma once
// Scoring trunk detections against ground truth, laid out like Table II of
// Durand-Petiteville et al. (RA-L 2018): precision and recall per range band
// (0-5, 5-10, 10+ m by default) and in total, plus position error.
//
// Matching is one-to-one: candidate pairs within matchRadius are taken in order
// of increasing distance (greedy assignment). A detection's band is given by its
// own range, a truth's band by the truth's range: precision in a band counts the
// detections in it, recall the truths in it.
#include <string>
#include <vector>

#include "annotation/frame_truth.h"
#include "eval/metrics_export.h"

namespace orchard {

struct DetectedTrunk {
  double x = 0;
  double y = 0;
};

struct TrunkEvalOptions {
  double matchRadius = 0.5;                // m
  std::vector<double> bandEdges{5.0, 10.0};  // m; bands [0,5), [5,10), [10,inf)
};

struct BandCounts {
  std::string name;       // "0-5 m", "5-10 m", "10+ m", "Total"
  int truths = 0;         // visible truths in the band
  int matchedTruths = 0;  // of which matched
  int detections = 0;     // detections in the band (excluding those matching invisible truths)
  int truePositives = 0;  // of which matched
  std::vector<double> errors;  // distances of those true positives to their truths, m
  double precision() const;  // NaN when there are no detections
  double recall() const;     // NaN when there are no truths
  double errorMean() const;  // NaN without errors
  double errorStd() const;   // corrected (n-1); NaN below 2 errors
};

struct TrunkMatch {
  int detection = -1;
  int truth = -1;
  double distance = 0;
};

struct TrunkEvaluation {
  std::vector<BandCounts> bands;  // one per band, then "Total"
  std::vector<TrunkMatch> matches;  // detections matched to visible truths (true positives)
  // Detections matched to invisible truths: "don't care", in neither count.
  std::vector<TrunkMatch> ignoredMatches;
  std::vector<int> falsePositives;  // detection indices
  std::vector<int> missed;          // visible truth indices
  std::vector<double> errors;       // matched distances to visible truths, m
  int frames = 0;                   // 1 from evaluateTrunks, summed by accumulate
  double errorMean() const;  // NaN without errors
  double errorStd() const;   // corrected (n-1) standard deviation; NaN below 2 errors
  // Adds another frame's counts and errors. Indices are not kept: the index
  // lists (matches, ignoredMatches, falsePositives, missed) are cleared, since
  // indices of different frames cannot be told apart. An empty evaluation
  // (no bands, e.g. default-constructed) adopts the other's band layout;
  // otherwise the band names must agree, else orchard::Error.
  void accumulate(const TrunkEvaluation& other);
};

// Throws orchard::Error on a negative or non-finite matchRadius, on band edges
// that are not positive, finite and strictly increasing, and on non-finite
// detection or truth coordinates.
TrunkEvaluation evaluateTrunks(const std::vector<DetectedTrunk>& detections,
                               const FrameTruth& truth, const TrunkEvalOptions& options = {});

// Table II layout: rows "Number of tree", "Precision", "Recall"; columns bands;
// percentages with one decimal, "N/A" where undefined. A non-empty title becomes
// a "### title" heading above the table; a position error line follows it.
std::string evaluationMarkdown(const TrunkEvaluation& eval, const std::string& title);
// Header band,truths,matched_truths,detections,true_positives,precision,recall,
// error_mean_m,error_std_m; one row per band then Total. Precision and recall
// are fractions (0..1); a band's position error is that of its true
// positives (banded by the detection's range); empty cells mean undefined (NaN).
std::string evaluationCsv(const TrunkEvaluation& eval);
// {"frames", "bands":[...], "position_error_m":{"mean","std","count"},
//  "false_positives":[...], "missed":[...]}; null for NaN.
std::string evaluationJson(const TrunkEvaluation& eval);  // pretty JSON text
// The three renderings above, for metrics exports (the Markdown without a title).
EvaluationText evaluationText(const TrunkEvaluation& eval);

}  // namespace orchard
