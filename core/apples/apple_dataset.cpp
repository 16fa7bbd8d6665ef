#include "apples/apple_dataset.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "apples/apple_inputs.h"
#include "framework/errors.h"

namespace orchard::apples {

std::vector<AppleBatchInput> loadAppleInputs(const Dataset& dataset, std::vector<std::string>* filesRead) {
  std::vector<AppleBatchInput> inputs;
  for (const DatasetFrame& f : dataset.frames) {
    AppleInputFiles in;
    in.frame = f.frame;
    std::error_code ec;
    if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) in.truth = f.truth;
    inputs.push_back(loadAppleInput(in, filesRead));
  }
  return inputs;
}

EvaluationText appleEvaluationText(const AppleEvaluation& e) {
  return {appleEvaluationMarkdown(e, ""), appleEvaluationCsv(e), nlohmann::json::parse(appleEvaluationJson(e))};
}

MetricsExport appleMetricsExport(const AppleBatchResult& result, const std::string& title, nlohmann::json provenance) {
  MetricsExport m;
  m.title = title;
  m.provenance = std::move(provenance);
  if (result.total) m.total = appleEvaluationText(*result.total);
  for (const auto& f : result.frames)
    if (f.evaluation)
      m.frames.emplace_back(std::filesystem::path(f.name).filename().string(), appleEvaluationText(*f.evaluation));
  return m;
}

std::vector<AppleSweepPoint> sweepApples(const std::vector<AppleBatchInput>& inputs, const ParamSet& params,
                                         const std::string& key, const SweepRange& range,
                                         const AppleEvalOptions& evalOptions, const CancelToken& cancel) {
  const ParamSpec& spec = params.spec(key);  // throws for an unknown key
  const std::vector<double> values = range.values();
  for (double v : values) spec.validate(v);
  std::vector<const AppleBatchInput*> scored;
  for (const auto& in : inputs)
    if (in.truth) scored.push_back(&in);
  if (scored.empty())
    throw Error("a sweep needs ground truth, and none of the " + std::to_string(inputs.size()) + " frames has any");
  std::vector<AppleFrame> frames(scored.size());
  for (std::size_t i = 0; i < scored.size(); ++i) scored[i]->frame.applyTo(frames[i]);
  std::vector<AppleSweepPoint> out;
  ParamSet p = params;
  for (double v : values) {
    p.set(key, v);
    AppleSweepPoint point{v, {}};
    for (std::size_t i = 0; i < scored.size(); ++i) {
      cancel.check();
      applePipeline().run(p, frames[i], cancel);  // upstream of `key` comes from the cache
      AppleEvalOptions o = evalOptions;
      o.exhaustiveTruth = scored[i]->truthExhaustive;
      const AppleEvaluation e = evaluateApples(detectedApples(frames[i]), *scored[i]->truth, o);
      if (i == 0) point.evaluation = e;
      else point.evaluation.accumulate(e);
    }
    out.push_back(std::move(point));
  }
  return out;
}

std::string appleSweepCsv(const std::string& key, const std::vector<AppleSweepPoint>& points) {
  std::ostringstream csv;
  csv << key << ",tpr,fpr,true_positives,truths,detections,dd_mean_mm,dd_std_mm\n";
  const auto cell = [&csv](double x) {
    csv << ',';
    if (std::isfinite(x)) csv << std::setprecision(6) << x;
  };
  for (const auto& pt : points) {
    const AppleEvaluation& e = pt.evaluation;
    csv << std::setprecision(10) << pt.value;
    cell(e.all().tpr());
    cell(e.fpr());
    csv << ',' << e.all().truePositives << ',' << e.all().truths << ',' << e.detections;
    cell(mean(e.all().dd) * 1000);
    cell(correctedStd(e.all().dd) * 1000);
    csv << "\n";
  }
  return csv.str();
}

int bestAppleSweepPoint(const std::vector<AppleSweepPoint>& points) {
  int best = -1;
  double bestScore = -1e9;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double tpr = points[i].evaluation.all().tpr();
    if (!std::isfinite(tpr)) continue;
    const double fpr = points[i].evaluation.fpr();
    const double score = tpr - (std::isfinite(fpr) ? fpr : 0.0);
    if (score > bestScore) bestScore = score, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace orchard::apples
