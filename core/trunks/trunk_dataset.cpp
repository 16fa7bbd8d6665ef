#include "trunks/trunk_dataset.h"

#include <filesystem>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"
#include "io/cloud_io.h"

namespace orchard::trunks {

std::vector<TrunkBatchInput> loadTrunkInputs(const Dataset& dataset, std::vector<std::string>* filesRead) {
  std::vector<TrunkBatchInput> inputs;
  for (const DatasetFrame& f : dataset.frames) {
    TrunkBatchInput in;
    in.name = f.frame;
    in.cloud = std::make_shared<PointCloud>(loadCloud(f.frame));
    if (filesRead) filesRead->push_back(f.frame);
    std::error_code ec;
    if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) {
      in.truth = loadFrameTruth(f.truth);
      if (filesRead) filesRead->push_back(f.truth);
    }
    inputs.push_back(std::move(in));
  }
  return inputs;
}

MetricsExport trunkMetricsExport(const TrunkBatchResult& result, const std::string& title,
                                 nlohmann::json provenance) {
  MetricsExport m;
  m.title = title;
  m.provenance = std::move(provenance);
  if (result.total) m.total = evaluationText(*result.total);
  for (const auto& f : result.frames)
    if (f.evaluation) m.frames.emplace_back(std::filesystem::path(f.name).filename().string(), evaluationText(*f.evaluation));
  return m;
}

}  // namespace orchard::trunks
