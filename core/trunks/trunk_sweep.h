#pragma once
// Sweeping one parameter over a range across a set of frames with ground
// truth, scoring each value: the data behind precision-recall and
// metric-versus-parameter curves (CLI `sweep`, and later the GUI's plots).
// Each frame keeps its pipeline cache across values, so only the stages from
// the swept parameter's stage on are re-run.
#include <string>
#include <vector>

#include "eval/trunk_eval.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "trunks/trunk_batch.h"

namespace orchard::trunks {

struct SweepRange {
  double from = 0, to = 0, step = 1;
  // "A:B:STEP" (STEP > 0, A <= B); throws ParamError naming the text.
  static SweepRange parse(const std::string& text);
  std::vector<double> values() const;  // A, A+STEP, ... <= B (at most 10,000)
};

struct SweepPoint {
  double value = 0;
  TrunkEvaluation evaluation;  // accumulated over the frames
};

// Every input needs ground truth. Values outside the parameter's range are an
// error naming the key; the sweep is cancellable between values.
std::vector<SweepPoint> sweepTrunks(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                                    const std::string& key, const SweepRange& range,
                                    const TrunkEvalOptions& evalOptions, const CancelToken& cancel = {});

// One row per value: key,<band>_precision,<band>_recall,... ,error_mean_m
std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points);

}  // namespace orchard::trunks
