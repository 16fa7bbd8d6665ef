#include "core/toy/toy_pipeline.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "annotation/frame_truth.h"
#include "framework/errors.h"
#include "framework/param_bindings.h"
#include "registry/pipelines.h"

namespace orchard::toy {
namespace {

struct ToyParams {
  double threshold = 0.5;
  static const ParamBindings<ToyParams>& bindings() {
    static const auto b = ParamBindings<ToyParams>().add(
        &ToyParams::threshold, ParamSpec::real("threshold", "Threshold", 0.5, 0, 10, 0.1, "", "Keep values above this."));
    return b;
  }
};

struct ToyFrame {
  std::vector<double> values;
  StageCache cache;
  std::vector<double> kept;
};

const Pipeline<ToyFrame>& toyStages() {
  static const Pipeline<ToyFrame> p("toy", {{"keep", "1: Keep large values", ToyParams::bindings().specs(),
                                             [](StageContext& c, ToyFrame& f) {
                                               const ToyParams p = ToyParams::bindings().read(c.params);
                                               f.kept.clear();
                                               for (double v : f.values)
                                                 if (v > p.threshold) f.kept.push_back(v);
                                               c.report.count("kept", static_cast<double>(f.kept.size()));
                                             }}});
  return p;
}

struct ToyEvaluation {
  int truePositives = 0, falsePositives = 0, missed = 0;
  double precision() const { return truePositives + falsePositives ? double(truePositives) / (truePositives + falsePositives) : NAN; }
  double recall() const { return truePositives + missed ? double(truePositives) / (truePositives + missed) : NAN; }
};

const ToyEvaluation& typed(const Evaluation& e) { return std::any_cast<const ToyEvaluation&>(e); }

struct ToyInput {
  std::string name;
  std::vector<double> values;
  std::optional<FrameTruth> truth;
};

class ToyFrames : public FrameSet {
 public:
  explicit ToyFrames(std::vector<ToyInput> in) : in_(std::move(in)), frames_(in_.size()) {
    for (std::size_t i = 0; i < in_.size(); ++i) frames_[i].values = in_[i].values;
  }
  std::size_t size() const override { return in_.size(); }
  std::string name(std::size_t i) const override { return in_.at(i).name; }
  bool hasTruth(std::size_t i) const override { return in_.at(i).truth.has_value(); }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& t) override { in_.at(i).truth = t; }
  nlohmann::json run(std::size_t i, const ParamSet& params, int, const CancelToken& cancel) override {
    const RunReport r = toyStages().run(params, frames_.at(i), cancel);
    nlohmann::json j = {{"kept", frames_[i].kept}};
    addRunReportJson(r, j);
    j["repeat"] = 1;
    ran_ = true;
    return j;
  }
  std::optional<Evaluation> evaluate(std::size_t i, double radius) const override {
    if (!ran_ || !in_[i].truth) return std::nullopt;
    ToyEvaluation e;
    std::vector<bool> used(in_[i].truth->trunks.size(), false);
    for (double v : frames_[i].kept) {
      bool hit = false;
      for (std::size_t t = 0; t < used.size() && !hit; ++t)
        if (!used[t] && std::abs(in_[i].truth->trunks[t].x - v) <= radius) used[t] = hit = true;
      (hit ? e.truePositives : e.falsePositives)++;
    }
    for (bool u : used) e.missed += !u;
    return Evaluation(e);
  }
  void dumpImages(std::size_t, const std::string&) const override {}
  void release(std::size_t i) override { frames_.at(i).cache.inputChanged(); }
  std::unique_ptr<FrameSet> clone() const override { return std::make_unique<ToyFrames>(in_); }

 private:
  std::vector<ToyInput> in_;
  std::vector<ToyFrame> frames_;
  bool ran_ = false;
};

class ToyPipeline : public PipelineInterface {
 public:
  std::string id() const override { return "toy"; }
  std::string title() const override { return "Toy threshold"; }
  std::string paper() const override { return "none (a test pipeline)"; }
  std::string inputs() const override { return "text files of numbers (.toy)"; }
  const ParamSpecList& paramSpecs() const override { return toyStages().paramSpecs(); }
  std::vector<StageInfo> stages() const override { return stageInfos(toyStages()); }
  bool acceptsFrame(const std::string& path) const override {
    return std::filesystem::path(path).extension() == ".toy";
  }
  std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* read,
                                 std::vector<std::string>* skipped) const override {
    return std::make_unique<ToyFrames>(loadEachFrame(frames, skipped, [&](const FrameFiles& f) {
      std::ifstream in(f.frame);
      if (!in) throw IoError(f.frame, "cannot read the frame");
      ToyInput t{f.frame, {}, std::nullopt};
      for (double v; in >> v;) t.values.push_back(v);
      if (read) read->push_back(f.frame);
      std::error_code ec;
      if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) t.truth = loadFrameTruth(f.truth);
      return t;
    }));
  }
  std::string resultSummary(const nlohmann::json& r) const override {
    return std::to_string(r["kept"].size()) + " kept";
  }
  double defaultMatchRadius() const override { return 0.01; }
  std::string evaluationTitle() const override { return "Toy performance"; }
  void accumulate(Evaluation& total, const Evaluation& frame) const override {
    if (!total.has_value()) total = ToyEvaluation{};
    auto& t = std::any_cast<ToyEvaluation&>(total);
    t.truePositives += typed(frame).truePositives;
    t.falsePositives += typed(frame).falsePositives;
    t.missed += typed(frame).missed;
  }
  EvaluationText evaluationText(const Evaluation& e) const override {
    const auto& t = typed(e);
    std::ostringstream md, csv;
    md << "| TP | FP | missed |\n|---|---|---|\n| " << t.truePositives << " | " << t.falsePositives << " | " << t.missed << " |\n";
    csv << "tp,fp,missed\n" << t.truePositives << "," << t.falsePositives << "," << t.missed << "\n";
    return {md.str(), csv.str(), {{"tp", t.truePositives}, {"fp", t.falsePositives}, {"missed", t.missed}}};
  }
  std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const override {
    return (title.empty() ? "" : "### " + title + "\n\n") + evaluationText(e).markdown;
  }
  MetricList metrics(const Evaluation& e) const override {
    return {{"All", "precision", "Precision", typed(e).precision(), Metric::Better::Higher, true, ""},
            {"All", "recall", "Recall", typed(e).recall(), Metric::Better::Higher, true, ""}};
  }
  std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) const override {
    std::ostringstream csv;
    csv << key << ",recall\n";
    for (const auto& p : points) csv << p.value << "," << typed(p.evaluation).recall() << "\n";
    return csv.str();
  }
  int bestSweepPoint(const std::vector<SweepPoint>& points) const override {
    int best = -1;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (best < 0 || typed(points[i].evaluation).truePositives > typed(points[best].evaluation).truePositives)
        best = static_cast<int>(i);
    return best;
  }
  std::string bestSweepText(const SweepPoint& p) const override {
    return "TP " + std::to_string(typed(p.evaluation).truePositives);
  }
  std::pair<MetricRef, MetricRef> tradeOff() const override { return {{"All", "recall"}, {"All", "precision"}}; }
  MetricRef sweepScore() const override { return {"All", "recall"}; }
  std::string defaultSweepKey() const override { return ToyParams::bindings().keyOf(&ToyParams::threshold); }
  void demo(const DemoRequest&, std::ostream& out) const override { out << "toy demo\n"; }
};

}  // namespace

std::unique_ptr<PipelineInterface> makeToyPipeline() { return std::make_unique<ToyPipeline>(); }

void registerToyPipeline() {
  if (!findPipeline("toy")) registerPipeline(makeToyPipeline());
}

}  // namespace orchard::toy
