#include "apples/apple_sweep.h"

#include <cmath>
#include <iomanip>
#include <sstream>


namespace orchard::apples {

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
