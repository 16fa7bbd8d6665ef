#pragma once
// A batch's results file, the same for every pipeline: {"frames": [each
// frame's results with "file" and, when scored, "evaluation"], "evaluation":
// the total}. `evaluationJson` renders a pipeline's evaluation as JSON text.
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace orchard {

template <class Outcome, class Evaluation, class EvaluationJson>
nlohmann::json batchResultJson(const std::vector<Outcome>& frames, const std::optional<Evaluation>& total,
                               EvaluationJson evaluationJson) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : frames) {
    nlohmann::json j = f.results;
    j["file"] = f.name;
    if (f.evaluation) j["evaluation"] = nlohmann::json::parse(evaluationJson(*f.evaluation));
    list.push_back(std::move(j));
  }
  nlohmann::json out = {{"frames", list}};
  if (total) out["evaluation"] = nlohmann::json::parse(evaluationJson(*total));
  return out;
}

}  // namespace orchard
