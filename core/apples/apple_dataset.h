#pragma once
// The apple pipeline over a dataset: inputs from a Dataset (the same files the
// CLI's `apples run` reads), its metrics as a metrics export, and parameter
// sweeps -- the glue `orchardlab-cli eval/sweep` and the GUI share.
#include <string>
#include <vector>

#include "annotation/dataset.h"
#include "apples/apple_batch.h"
#include "eval/metrics_export.h"
#include "framework/cancel.h"
#include "framework/sweep_range.h"

namespace orchard::apples {

// Each frame by loadAppleInput's naming rules; its truth is the dataset's
// sidecar when that exists, else what loadAppleInput finds beside the frame
// (GRAP annotations), else none.
std::vector<AppleBatchInput> loadAppleInputs(const Dataset& dataset, std::vector<std::string>* filesRead);

EvaluationText appleEvaluationText(const AppleEvaluation& e);
MetricsExport appleMetricsExport(const AppleBatchResult& result, const std::string& title, nlohmann::json provenance);

struct AppleSweepPoint {
  double value = 0;
  AppleEvaluation evaluation;  // accumulated over the frames
};

// Scores the inputs with ground truth at each value (an error if none has
// any); each frame keeps its cache, so only the stages from the swept
// parameter's on re-run. Cancellable between frames.
std::vector<AppleSweepPoint> sweepApples(const std::vector<AppleBatchInput>& inputs, const ParamSet& params,
                                         const std::string& key, const SweepRange& range,
                                         const AppleEvalOptions& evalOptions, const CancelToken& cancel = {});
// key,tpr,fpr,true_positives,truths,detections,dd_mean_mm,dd_std_mm
std::string appleSweepCsv(const std::string& key, const std::vector<AppleSweepPoint>& points);
// Highest TPR - FPR (FPR taken as 0 where undefined); first on ties; -1 if none.
int bestAppleSweepPoint(const std::vector<AppleSweepPoint>& points);

}  // namespace orchard::apples
