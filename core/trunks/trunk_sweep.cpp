#include "trunks/trunk_sweep.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "framework/errors.h"
#include "trunks/trunk_interface.h"

namespace orchard::trunks {

// The generic sweep (framework/pipeline_interface.h) on frames in memory.
std::vector<SweepPoint> sweepTrunks(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                                    const std::string& key, const SweepRange& range,
                                    const TrunkEvalOptions& evalOptions, const CancelToken& cancel,
                                    const SweepProgress& progress) {
  auto frames = trunkFrameSet(inputs, evalOptions);
  std::vector<SweepPoint> out;
  for (const auto& p : sweepParameter(trunkInterface(), *frames, params, key, range, evalOptions.matchRadius, cancel, progress))
    out.push_back({p.value, std::any_cast<const TrunkEvaluation&>(p.evaluation)});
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
