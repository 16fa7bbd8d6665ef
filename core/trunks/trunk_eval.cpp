#include "trunks/trunk_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "framework/errors.h"

namespace orchard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : kNaN; }

// Shortest natural spelling of an edge ("5", "2.5"), so band names read like
// the paper's column headers.
std::string formatEdge(double edge) {
  std::ostringstream ss;
  ss << edge;
  return ss.str();
}

void validateOptions(const TrunkEvalOptions& options) {
  if (!std::isfinite(options.matchRadius) || options.matchRadius < 0)
    throw Error("trunk evaluation: matchRadius must be a finite, non-negative distance (got " +
                formatEdge(options.matchRadius) + ")");
  double previous = 0;
  for (double edge : options.bandEdges) {
    // A zero or repeated edge would create a band no range can fall into.
    if (!std::isfinite(edge) || edge <= previous)
      throw Error("trunk evaluation: band edges must be positive, finite and strictly increasing");
    previous = edge;
  }
}

std::vector<BandCounts> makeBands(const std::vector<double>& edges) {
  std::vector<BandCounts> bands;
  double lower = 0;
  for (double edge : edges) {
    BandCounts b;
    b.name = formatEdge(lower) + "-" + formatEdge(edge) + " m";
    bands.push_back(b);
    lower = edge;
  }
  BandCounts last;
  last.name = formatEdge(lower) + "+ m";
  bands.push_back(last);
  BandCounts total;
  total.name = "Total";
  bands.push_back(total);
  return bands;
}

// Bands are half-open [lower, upper): a range exactly on an edge belongs to the
// farther band, as in "5-10 m" starting at 5.
std::size_t bandOf(double range, const std::vector<double>& edges) {
  return static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), range) -
                                  edges.begin());
}

// CSV cells: empty for undefined values, which spreadsheet and pandas readers
// take as missing rather than as a string "nan".
std::string csvNumber(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

std::string percent(double v) {
  if (std::isnan(v)) return "N/A";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * v);
  return buf;
}

std::string metres(double v) {
  if (std::isnan(v)) return "N/A";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

nlohmann::ordered_json nullable(double v) {
  return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}

}  // namespace

double BandCounts::precision() const { return ratio(truePositives, detections); }
double BandCounts::recall() const { return ratio(matchedTruths, truths); }

namespace {

double meanOf(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (double e : v) sum += e;
  return sum / static_cast<double>(v.size());
}

double correctedStdOf(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  const double mean = meanOf(v);
  double sq = 0;
  for (double e : v) sq += (e - mean) * (e - mean);
  return std::sqrt(sq / static_cast<double>(v.size() - 1));
}

}  // namespace

double BandCounts::errorMean() const { return meanOf(errors); }
double BandCounts::errorStd() const { return correctedStdOf(errors); }
double TrunkEvaluation::errorMean() const { return meanOf(errors); }
double TrunkEvaluation::errorStd() const { return correctedStdOf(errors); }

void TrunkEvaluation::accumulate(const TrunkEvaluation& other) {
  // Copy first: accumulating an evaluation into itself must not read a vector
  // while appending to it.
  const std::vector<double> otherErrors = other.errors;
  if (!other.bands.empty()) {
    if (bands.empty()) {
      bands = other.bands;
      for (BandCounts& b : bands) {
        BandCounts empty;
        empty.name = b.name;
        b = std::move(empty);
      }
    }
    bool same = bands.size() == other.bands.size();
    for (std::size_t i = 0; same && i < bands.size(); ++i) same = bands[i].name == other.bands[i].name;
    if (!same) throw Error("trunk evaluation: cannot accumulate evaluations with different range bands");
    for (std::size_t i = 0; i < bands.size(); ++i) {
      const std::vector<double> bandErrors = other.bands[i].errors;  // copy: other may be *this
      bands[i].errors.insert(bands[i].errors.end(), bandErrors.begin(), bandErrors.end());
      bands[i].truths += other.bands[i].truths;
      bands[i].matchedTruths += other.bands[i].matchedTruths;
      bands[i].detections += other.bands[i].detections;
      bands[i].truePositives += other.bands[i].truePositives;
    }
  }
  errors.insert(errors.end(), otherErrors.begin(), otherErrors.end());
  frames += other.frames;
  matches.clear();
  ignoredMatches.clear();
  falsePositives.clear();
  missed.clear();
}

TrunkEvaluation evaluateTrunks(const std::vector<DetectedTrunk>& detections,
                               const FrameTruth& truth, const TrunkEvalOptions& options) {
  validateOptions(options);
  const auto& truths = truth.trunks;
  for (std::size_t d = 0; d < detections.size(); ++d)
    if (!std::isfinite(detections[d].x) || !std::isfinite(detections[d].y))
      throw Error("trunk evaluation: detection " + std::to_string(d) + " has a non-finite position");
  for (std::size_t t = 0; t < truths.size(); ++t)
    if (!std::isfinite(truths[t].x) || !std::isfinite(truths[t].y))
      throw Error("trunk evaluation: truth " + std::to_string(t) + " has a non-finite position");

  // Every candidate pair within the radius, nearest first. The (distance,
  // detection, truth) key makes equal distances resolve the same way on every
  // run and platform. Invisible truths take part so that a detection of a
  // hidden trunk is absorbed by it instead of becoming a false positive or
  // stealing a visible truth's match.
  struct Candidate {
    double distance;
    int detection;
    int truth;
  };
  std::vector<Candidate> candidates;
  for (std::size_t d = 0; d < detections.size(); ++d) {
    for (std::size_t t = 0; t < truths.size(); ++t) {
      const double dist = std::hypot(detections[d].x - truths[t].x, detections[d].y - truths[t].y);
      if (dist <= options.matchRadius)
        candidates.push_back({dist, static_cast<int>(d), static_cast<int>(t)});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.distance, a.detection, a.truth) < std::tie(b.distance, b.detection, b.truth);
  });

  std::vector<int> truthOfDetection(detections.size(), -1);
  std::vector<int> detectionOfTruth(truths.size(), -1);
  std::vector<double> distanceOfDetection(detections.size(), 0.0);
  for (const Candidate& c : candidates) {
    if (truthOfDetection[c.detection] >= 0 || detectionOfTruth[c.truth] >= 0) continue;
    truthOfDetection[c.detection] = c.truth;
    detectionOfTruth[c.truth] = c.detection;
    distanceOfDetection[c.detection] = c.distance;
  }

  TrunkEvaluation eval;
  eval.frames = 1;
  eval.bands = makeBands(options.bandEdges);
  BandCounts& total = eval.bands.back();

  for (std::size_t d = 0; d < detections.size(); ++d) {
    const int t = truthOfDetection[d];
    const TrunkMatch match{static_cast<int>(d), t, distanceOfDetection[d]};
    if (t >= 0 && !truths[t].visible) {
      eval.ignoredMatches.push_back(match);
      continue;
    }
    BandCounts& band = eval.bands[bandOf(std::hypot(detections[d].x, detections[d].y), options.bandEdges)];
    ++band.detections;
    ++total.detections;
    if (t >= 0) {
      ++band.truePositives;
      ++total.truePositives;
      band.errors.push_back(match.distance);
      total.errors.push_back(match.distance);
      eval.matches.push_back(match);
      eval.errors.push_back(match.distance);
    } else {
      eval.falsePositives.push_back(static_cast<int>(d));
    }
  }

  for (std::size_t t = 0; t < truths.size(); ++t) {
    if (!truths[t].visible) continue;
    BandCounts& band = eval.bands[bandOf(std::hypot(truths[t].x, truths[t].y), options.bandEdges)];
    ++band.truths;
    ++total.truths;
    if (detectionOfTruth[t] >= 0) {
      ++band.matchedTruths;
      ++total.matchedTruths;
    } else {
      eval.missed.push_back(static_cast<int>(t));
    }
  }
  return eval;
}

std::string evaluationMarkdown(const TrunkEvaluation& eval, const std::string& title) {
  std::ostringstream md;
  if (!title.empty()) md << "### " << title << "\n\n";
  md << "| |";
  for (const BandCounts& b : eval.bands) md << ' ' << b.name << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < eval.bands.size(); ++i) md << "---|";
  md << "\n| Number of tree |";
  for (const BandCounts& b : eval.bands) md << ' ' << b.truths << " |";
  md << "\n| Precision |";
  for (const BandCounts& b : eval.bands) md << ' ' << percent(b.precision()) << " |";
  md << "\n| Recall |";
  for (const BandCounts& b : eval.bands) md << ' ' << percent(b.recall()) << " |";
  md << "\n| Position error (m) |";
  for (const BandCounts& b : eval.bands)
    md << ' ' << (b.errors.empty() ? std::string("N/A")
                                   : metres(b.errorMean()) + (b.errors.size() > 1 ? " \u00b1 " + metres(b.errorStd()) : ""))
       << " |";
  md << "\n\n";
  const std::size_t n = eval.errors.size();
  if (n == 0) {
    md << "Position error: N/A (no matches)\n";
  } else {
    md << "Position error: " << metres(eval.errorMean()) << " \u00b1 " << metres(eval.errorStd())
       << " m (mean \u00b1 std over " << n << (n == 1 ? " match" : " matches") << ")\n";
  }
  return md.str();
}

std::string evaluationCsv(const TrunkEvaluation& eval) {
  std::ostringstream csv;
  csv << "band,truths,matched_truths,detections,true_positives,precision,recall,error_mean_m,"
         "error_std_m\n";
  for (std::size_t i = 0; i < eval.bands.size(); ++i) {
    const BandCounts& b = eval.bands[i];
    csv << b.name << ',' << b.truths << ',' << b.matchedTruths << ',' << b.detections << ','
        << b.truePositives << ',' << csvNumber(b.precision()) << ',' << csvNumber(b.recall()) << ',';
    csv << csvNumber(b.errorMean()) << ',' << csvNumber(b.errorStd()) << '\n';
  }
  return csv.str();
}

std::string evaluationJson(const TrunkEvaluation& eval) {
  using oj = nlohmann::ordered_json;
  oj root;
  root["frames"] = eval.frames;
  oj bands = oj::array();
  for (const BandCounts& b : eval.bands) {
    oj e;
    e["name"] = b.name;
    e["truths"] = b.truths;
    e["matched_truths"] = b.matchedTruths;
    e["detections"] = b.detections;
    e["true_positives"] = b.truePositives;
    e["precision"] = nullable(b.precision());
    e["recall"] = nullable(b.recall());
    e["error_mean_m"] = nullable(b.errorMean());
    e["error_std_m"] = nullable(b.errorStd());
    bands.push_back(std::move(e));
  }
  root["bands"] = std::move(bands);
  oj err;
  err["mean"] = nullable(eval.errorMean());
  err["std"] = nullable(eval.errorStd());
  err["count"] = eval.errors.size();
  root["position_error_m"] = std::move(err);
  root["false_positives"] = eval.falsePositives;
  root["missed"] = eval.missed;
  return root.dump(2) + "\n";
}

EvaluationText evaluationText(const TrunkEvaluation& eval) {
  return {evaluationMarkdown(eval, ""), evaluationCsv(eval), nlohmann::json::parse(evaluationJson(eval))};
}

}  // namespace orchard
