#pragma once
// A dataset as trunk-pipeline inputs, and a batch result as a metrics export:
// the glue `orchardlab-cli eval DATASET` and the GUI's dataset metrics share.
#include <string>
#include <vector>

#include "annotation/dataset.h"
#include "eval/metrics_export.h"
#include "trunks/trunk_batch.h"

namespace orchard::trunks {

// Loads every frame's cloud and, where its sidecar exists, its ground truth
// (a corrupt sidecar is an IoError naming it). filesRead collects every file
// read, for provenance.
std::vector<TrunkBatchInput> loadTrunkInputs(const Dataset& dataset, std::vector<std::string>* filesRead);

// Per-frame and total tables of a batch (frames without ground truth are left
// out of the tables), with the given provenance.
MetricsExport trunkMetricsExport(const TrunkBatchResult& result, const std::string& title,
                                 nlohmann::json provenance);

}  // namespace orchard::trunks
