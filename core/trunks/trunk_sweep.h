#pragma once
// Sweeping one parameter over a range across a set of frames with ground
// truth, scoring each value: the data behind precision-recall and
// metric-versus-parameter curves (CLI `sweep`, and later the GUI's plots).
// Each frame keeps its pipeline cache across values, so only the stages from
// the swept parameter's stage on are re-run.
#include <functional>
#include <string>
#include <vector>

#include "trunks/trunk_eval.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"
#include "framework/sweep_range.h"
#include "trunks/trunk_batch.h"

namespace orchard::trunks {

using orchard::SweepRange;

struct SweepPoint {
  double value = 0;
  TrunkEvaluation evaluation;  // accumulated over the frames
};

using orchard::SweepProgress;

// Scores the inputs that have ground truth (an error if none has). Values
// outside the parameter's range are an error naming the key; the sweep is
// cancellable between frames.
std::vector<SweepPoint> sweepTrunks(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                                    const std::string& key, const SweepRange& range,
                                    const TrunkEvalOptions& evalOptions, const CancelToken& cancel = {},
                                    const SweepProgress& progress = {});

// F1 of precision and recall; NaN when either is undefined.
double f1Score(const BandCounts& band);
// Index of the value with the best F1 over all bands ("Total"); the smallest
// such value on ties; -1 when no value has a defined F1.
int bestSweepPoint(const std::vector<SweepPoint>& points);

// One row per value: key,<band> precision,<band> recall,...,Total f1,error_mean_m
std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points);

}  // namespace orchard::trunks
