#include "apples/apple_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "framework/errors.h"

namespace orchard::apples {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<AppleGroupStats> makeGroups() {
  std::vector<AppleGroupStats> g(4);
  g[0].name = "Fully visible";
  g[1].name = "Partially visible";
  g[2].name = "Unknown visibility";
  g[3].name = "All";
  return g;
}

std::size_t groupOf(AppleVisibility v) {
  switch (v) {
    case AppleVisibility::Full: return 0;
    case AppleVisibility::Partial: return 1;
    default: return 2;
  }
}

std::string fixed(double v, const char* fmt) {
  if (std::isnan(v)) return "N/A";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string csvNumber(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

nlohmann::ordered_json nullable(double v) {
  return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}

}  // namespace

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double correctedStd(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  const double m = mean(v);
  double sq = 0;
  for (double x : v) sq += (x - m) * (x - m);
  return std::sqrt(sq / static_cast<double>(v.size() - 1));
}

double AppleGroupStats::tpr() const { return truths > 0 ? static_cast<double>(truePositives) / truths : kNaN; }

double AppleEvaluation::fpr() const {
  if (!fprDefined || groups.empty() || all().truths == 0) return kNaN;
  return static_cast<double>(falsePositives) / all().truths;
}

void AppleEvaluation::accumulate(const AppleEvaluation& other) {
  const AppleEvaluation o = other;  // accumulating into itself must not append while reading
  if (groups.empty()) groups = makeGroups();
  for (std::size_t g = 0; g < groups.size() && g < o.groups.size(); ++g) {
    groups[g].truths += o.groups[g].truths;
    groups[g].truePositives += o.groups[g].truePositives;
    for (auto [dst, src] : {std::pair{&groups[g].dx, &o.groups[g].dx}, std::pair{&groups[g].dy, &o.groups[g].dy},
                            std::pair{&groups[g].dz, &o.groups[g].dz}, std::pair{&groups[g].dd, &o.groups[g].dd}})
      dst->insert(dst->end(), src->begin(), src->end());
  }
  detections += o.detections;
  falsePositives += o.falsePositives;
  unlabelled += o.unlabelled;
  ignored += o.ignored;
  fprDefined = fprDefined && o.fprDefined;
  frames += o.frames;
  matches.clear();
  falsePositiveIndices.clear();
  missed.clear();
}

AppleEvaluation evaluateApples(const std::vector<DetectedApple>& detections, const AppleTruthList& truths,
                               const AppleEvalOptions& options) {
  if (!std::isfinite(options.matchRadius) || options.matchRadius <= 0)
    throw Error("apple evaluation: matchRadius must be a positive distance");
  for (std::size_t d = 0; d < detections.size(); ++d)
    if (!detections[d].centre.allFinite() || !std::isfinite(detections[d].diameter))
      throw Error("apple evaluation: detection " + std::to_string(d) + " has a non-finite centre or diameter");
  for (std::size_t t = 0; t < truths.size(); ++t) {
    const AppleTruth& a = truths[t];
    const bool boxOk = !a.box || (std::isfinite(a.box->u0) && std::isfinite(a.box->u1) && std::isfinite(a.box->v0) &&
                                  std::isfinite(a.box->v1) && a.box->u0 <= a.box->u1 && a.box->v0 <= a.box->v1);
    if (!a.centre.allFinite() || !std::isfinite(a.diameter) || !boxOk)
      throw Error("apple evaluation: truth " + std::to_string(t) + (a.id.empty() ? "" : " (" + a.id + ")") +
                  " has a non-finite centre or diameter, or a malformed box");
  }
  struct Candidate {
    double cost;
    int d, t;
  };
  std::vector<Candidate> cands;
  for (std::size_t t = 0; t < truths.size(); ++t) {
    const AppleTruth& a = truths[t];
    const bool byBox = !a.centreKnown && a.box;
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const DetectedApple& det = detections[d];
      if (byBox) {
        if (!std::isfinite(det.u) || !std::isfinite(det.v) || !a.box->contains(det.u, det.v)) continue;
        const double cu = 0.5 * (a.box->u0 + a.box->u1), cv = 0.5 * (a.box->v0 + a.box->v1);
        const double half = 0.5 * std::hypot(a.box->u1 - a.box->u0, a.box->v1 - a.box->v0);
        cands.push_back({std::hypot(det.u - cu, det.v - cv) / std::max(half, 1e-9), static_cast<int>(d), static_cast<int>(t)});
      } else {
        const double dist = (det.centre - a.centre).norm();
        if (dist <= options.matchRadius) cands.push_back({dist / options.matchRadius, static_cast<int>(d), static_cast<int>(t)});
      }
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.cost, a.d, a.t) < std::tie(b.cost, b.d, b.t);
  });
  std::vector<int> truthOf(detections.size(), -1), detOf(truths.size(), -1);
  AppleEvaluation e;
  e.frames = 1;
  e.groups = makeGroups();
  e.fprDefined = options.exhaustiveTruth;
  e.detections = static_cast<int>(detections.size());
  for (const Candidate& c : cands) {
    if (truthOf[static_cast<std::size_t>(c.d)] >= 0 || detOf[static_cast<std::size_t>(c.t)] >= 0) continue;
    truthOf[static_cast<std::size_t>(c.d)] = c.t;
    detOf[static_cast<std::size_t>(c.t)] = c.d;
    e.matches.push_back({c.d, c.t, c.cost});
  }
  auto ignoredKind = [&](const AppleTruth& a) {
    return std::find(options.ignoredKinds.begin(), options.ignoredKinds.end(), a.kind) != options.ignoredKinds.end();
  };
  for (std::size_t t = 0; t < truths.size(); ++t) {
    const AppleTruth& a = truths[t];
    if (ignoredKind(a)) continue;
    for (std::size_t g : {groupOf(a.visibility), std::size_t{3}}) {
      AppleGroupStats& s = e.groups[g];
      ++s.truths;
      const int d = detOf[t];
      if (d < 0) continue;
      ++s.truePositives;
      const DetectedApple& det = detections[static_cast<std::size_t>(d)];
      if (a.centreKnown) {
        s.dx.push_back(det.centre.x() - a.centre.x());
        s.dy.push_back(det.centre.y() - a.centre.y());
        s.dz.push_back(det.centre.z() - a.centre.z());
      }
      if (a.diameter > 0) s.dd.push_back(det.diameter - a.diameter);
    }
    if (detOf[t] < 0) e.missed.push_back(static_cast<int>(t));
  }
  for (std::size_t d = 0; d < detections.size(); ++d) {
    const int t = truthOf[d];
    if (t >= 0) {
      e.ignored += ignoredKind(truths[static_cast<std::size_t>(t)]);
      continue;
    }
    if (options.exhaustiveTruth) {
      ++e.falsePositives;
      e.falsePositiveIndices.push_back(static_cast<int>(d));
    } else {
      ++e.unlabelled;
    }
  }
  return e;
}

std::string appleEvaluationMarkdown(const AppleEvaluation& e, const std::string& title) {
  std::ostringstream md;
  if (!title.empty()) md << "### " << title << "\n\n";
  md << "| | Total fruits | True positive (TPR) |\n|---|---|---|\n";
  for (const auto& g : e.groups) {
    if (g.truths == 0 && g.name != "All") continue;
    md << "| " << g.name << " | " << g.truths << " | " << g.truePositives << " (" << fixed(100 * g.tpr(), "%.1f%%")
       << ") |\n";
  }
  md << "\nDetections: " << e.detections << "; false positives: ";
  if (e.fprDefined) md << e.falsePositives << " (FPR " << fixed(100 * e.fpr(), "%.1f%%") << ")";
  else md << "N/A (not every fruit is labelled; " << e.unlabelled << " detections match no label)";
  md << "; frames: " << e.frames << "\n\n";
  md << "| Errors (mm) | | Δx | Δy | Δz | Δd |\n|---|---|---|---|---|---|\n";
  for (const auto& g : e.groups) {
    if (g.truePositives == 0 && g.name != "All") continue;
    const std::string n = "N = " + std::to_string(std::max(g.dd.size(), g.dx.size()));
    md << "| " << g.name << " (" << n << ") | μ | " << fixed(1000 * mean(g.dx), "%.1f") << " | "
       << fixed(1000 * mean(g.dy), "%.1f") << " | " << fixed(1000 * mean(g.dz), "%.1f") << " | "
       << fixed(1000 * mean(g.dd), "%.1f") << " |\n";
    md << "| | s | " << fixed(1000 * correctedStd(g.dx), "%.1f") << " | " << fixed(1000 * correctedStd(g.dy), "%.1f")
       << " | " << fixed(1000 * correctedStd(g.dz), "%.1f") << " | " << fixed(1000 * correctedStd(g.dd), "%.1f") << " |\n";
  }
  return md.str();
}

std::string appleEvaluationCsv(const AppleEvaluation& e) {
  std::ostringstream csv;
  csv << "group,truths,true_positives,tpr";
  for (const char* q : {"dx", "dy", "dz", "dd"}) csv << ',' << q << "_mean_mm," << q << "_std_mm";
  csv << ",n_position,n_diameter,detections,false_positives,unlabelled,fpr\n";
  for (const auto& g : e.groups) {
    csv << g.name << ',' << g.truths << ',' << g.truePositives << ',' << csvNumber(g.tpr());
    for (const auto* v : {&g.dx, &g.dy, &g.dz, &g.dd})
      csv << ',' << csvNumber(1000 * mean(*v)) << ',' << csvNumber(1000 * correctedStd(*v));
    csv << ',' << g.dx.size() << ',' << g.dd.size() << ',' << e.detections << ',' << e.falsePositives << ','
        << e.unlabelled << ',' << csvNumber(e.fpr()) << '\n';
  }
  return csv.str();
}

std::string appleEvaluationJson(const AppleEvaluation& e) {
  using oj = nlohmann::ordered_json;
  oj root;
  root["frames"] = e.frames;
  root["detections"] = e.detections;
  root["false_positives"] = e.falsePositives;
  root["unlabelled_detections"] = e.unlabelled;
  root["ignored_detections"] = e.ignored;
  root["fpr"] = nullable(e.fpr());
  oj groups = oj::array();
  for (const auto& g : e.groups) {
    oj j;
    j["name"] = g.name;
    j["truths"] = g.truths;
    j["true_positives"] = g.truePositives;
    j["tpr"] = nullable(g.tpr());
    for (auto [key, v] : {std::pair{"dx_m", &g.dx}, std::pair{"dy_m", &g.dy}, std::pair{"dz_m", &g.dz},
                          std::pair{"diameter_error_m", &g.dd}})
      j[key] = {{"mean", nullable(mean(*v))}, {"std", nullable(correctedStd(*v))}, {"count", v->size()}};
    groups.push_back(std::move(j));
  }
  root["groups"] = std::move(groups);
  root["missed"] = e.missed;
  root["false_positive_detections"] = e.falsePositiveIndices;
  return root.dump(2) + "\n";
}

}  // namespace orchard::apples
