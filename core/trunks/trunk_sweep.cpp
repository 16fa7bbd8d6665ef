#include "trunks/trunk_sweep.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "framework/errors.h"

namespace orchard::trunks {

std::vector<SweepPoint> sweepTrunks(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                                    const std::string& key, const SweepRange& range,
                                    const TrunkEvalOptions& evalOptions, const CancelToken& cancel,
                                    const SweepProgress& progress) {
  const ParamSpec& spec = params.spec(key);  // throws for an unknown key
  for (double v : range.values()) spec.validate(v);
  // Frames nobody has annotated yet cannot be scored; the sweep uses the rest.
  std::vector<const TrunkBatchInput*> scored;
  for (const auto& in : inputs)
    if (in.truth) scored.push_back(&in);
  if (scored.empty()) throw Error("a sweep needs ground truth, and none of the " + std::to_string(inputs.size()) +
                                  " frames has any");
  const TrunkPipeline& pipeline = trunkPipeline();
  std::vector<TrunkFrame> frames(scored.size());
  for (std::size_t i = 0; i < scored.size(); ++i) frames[i].setCloud(scored[i]->cloud);
  const std::vector<double> values = range.values();
  const int total = static_cast<int>(values.size() * scored.size());
  std::vector<SweepPoint> out;
  ParamSet p = params;
  for (double v : values) {
    cancel.check();
    p.set(key, v);
    SweepPoint point{v, {}};
    for (std::size_t i = 0; i < scored.size(); ++i) {
      pipeline.run(p, frames[i], cancel);  // upstream of `key` comes from the cache
      point.evaluation.accumulate(evaluateTrunks(acceptedTrunks(frames[i]), *scored[i]->truth, evalOptions));
      if (progress) progress(static_cast<int>(out.size() * scored.size() + i + 1), total);
    }
    out.push_back(std::move(point));
  }
  return out;
}

double f1Score(const BandCounts& b) {
  const double p = b.precision(), r = b.recall();
  if (!std::isfinite(p) || !std::isfinite(r)) return NAN;
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

int bestSweepPoint(const std::vector<SweepPoint>& points) {
  int best = -1;
  double bestF1 = -1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].evaluation.bands.empty()) continue;
    const double f = f1Score(points[i].evaluation.bands.back());
    if (std::isfinite(f) && f > bestF1) {  // strict: the first of equal values wins
      bestF1 = f;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) {
  std::ostringstream csv;
  csv << key;
  if (!points.empty())
    for (const auto& b : points.front().evaluation.bands) csv << "," << b.name << " precision," << b.name << " recall";
  csv << ",Total f1,error_mean_m\n";
  const auto cell = [&csv](double x) {
    csv << ',';
    if (std::isfinite(x)) csv << std::setprecision(6) << x;
  };
  for (const auto& pt : points) {
    csv << std::setprecision(10) << pt.value;
    for (const auto& b : pt.evaluation.bands) {
      cell(b.precision());
      cell(b.recall());
    }
    cell(pt.evaluation.bands.empty() ? NAN : f1Score(pt.evaluation.bands.back()));
    cell(pt.evaluation.errorMean());
    csv << "\n";
  }
  return csv.str();
}

}  // namespace orchard::trunks
