#include "trunks/trunk_sweep.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "framework/errors.h"

namespace orchard::trunks {

SweepRange SweepRange::parse(const std::string& text) {
  SweepRange r;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> r.from >> c1 >> r.to >> c2 >> r.step) || c1 != ':' || c2 != ':' || !in.eof())
    throw ParamError("range '" + text + "' is not of the form A:B:STEP");
  if (!(r.step > 0) || r.from > r.to)
    throw ParamError("range '" + text + "': STEP must be > 0 and A <= B");
  if ((r.to - r.from) / r.step > 10000) throw ParamError("range '" + text + "' has more than 10,000 values");
  return r;
}

std::vector<double> SweepRange::values() const {
  std::vector<double> v;
  const long n = static_cast<long>(std::floor((to - from) / step + 1e-9));
  for (long i = 0; i <= n; ++i) v.push_back(from + static_cast<double>(i) * step);
  return v;
}

std::vector<SweepPoint> sweepTrunks(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                                    const std::string& key, const SweepRange& range,
                                    const TrunkEvalOptions& evalOptions, const CancelToken& cancel) {
  const ParamSpec& spec = params.spec(key);  // throws for an unknown key
  for (double v : range.values()) spec.validate(v);
  for (const auto& in : inputs)
    if (!in.truth) throw Error(in.name + ": a sweep needs ground truth for every frame");
  const TrunkPipeline& pipeline = trunkPipeline();
  std::vector<TrunkFrame> frames(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) frames[i].setCloud(inputs[i].cloud);
  std::vector<SweepPoint> out;
  ParamSet p = params;
  for (double v : range.values()) {
    cancel.check();
    p.set(key, v);
    SweepPoint point{v, {}};
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      pipeline.run(p, frames[i], cancel);  // upstream of `key` comes from the cache
      point.evaluation.accumulate(evaluateTrunks(acceptedTrunks(frames[i]), *inputs[i].truth, evalOptions));
    }
    out.push_back(std::move(point));
  }
  return out;
}

std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) {
  std::ostringstream csv;
  csv << key;
  if (!points.empty())
    for (const auto& b : points.front().evaluation.bands) csv << "," << b.name << " precision," << b.name << " recall";
  csv << ",error_mean_m\n";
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
    cell(pt.evaluation.errorMean());
    csv << "\n";
  }
  return csv.str();
}

}  // namespace orchard::trunks
