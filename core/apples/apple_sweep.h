#pragma once
// The apple pipeline's sweep figures: a sweep's points as CSV and the best
// one. The sweep itself is the generic one (framework/pipeline_interface.h).
#include <string>
#include <vector>

#include "apples/apple_eval.h"

namespace orchard::apples {

struct AppleSweepPoint {
  double value = 0;
  AppleEvaluation evaluation;  // accumulated over the frames
};

// key,tpr,fpr,true_positives,truths,detections,dd_mean_mm,dd_std_mm
std::string appleSweepCsv(const std::string& key, const std::vector<AppleSweepPoint>& points);
// Highest TPR - FPR (FPR taken as 0 where undefined); first on ties; -1 if none.
int bestAppleSweepPoint(const std::vector<AppleSweepPoint>& points);

}  // namespace orchard::apples
