#include "trunks/trunk_interface.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <ostream>
#include <sstream>

#include "annotation/frame_truth.h"
#include "trunks/trunk_scenes.h"
#include "trunks/trunk_truth_json.h"
#include "framework/errors.h"
#include "framework/frame_slots.h"
#include "io/cloud_io.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_overlay.h"
#include "trunks/trunk_sweep.h"

namespace orchard::trunks {
namespace {

const TrunkEvaluation& typed(const Evaluation& e) { return std::any_cast<const TrunkEvaluation&>(e); }

// Table II's figures per band, for panels and sweep charts.
MetricList trunkMetrics(const TrunkEvaluation& e) {
  using B = Metric::Better;
  const auto ratio = [](int a, int b) { return std::to_string(a) + " / " + std::to_string(b); };
  MetricList out;
  for (const BandCounts& b : e.bands) {
    std::ostringstream err;
    err << std::fixed << std::setprecision(3);
    if (!std::isfinite(b.errorMean())) err << "N/A";
    else {
      err << b.errorMean();
      if (std::isfinite(b.errorStd())) err << " ± " << b.errorStd();
      err << " m";
    }
    out.push_back({b.name, "precision", "Precision", b.precision(), B::Higher, true, ""});
    out.push_back({b.name, "recall", "Recall", b.recall(), B::Higher, true, ""});
    out.push_back({b.name, "truths", "Matched / truths", static_cast<double>(b.truths), B::Neither, false,
                   ratio(b.matchedTruths, b.truths)});
    out.push_back({b.name, "detections", "TP / detections", static_cast<double>(b.detections), B::Neither, false,
                   ratio(b.truePositives, b.detections)});
    out.push_back({b.name, "error_mean", "Position error", b.errorMean(), B::Lower, false, err.str()});
    out.push_back({b.name, "f1", "F1", f1Score(b), B::Higher, true, ""});
  }
  return out;
}

class TrunkFrameSet : public FrameSet {
 public:
  TrunkFrameSet(std::vector<TrunkBatchInput> inputs, const TrunkEvalOptions& options)
      : inputs_(std::move(inputs)),
        slots_(inputs_.size(), [this](std::size_t i, TrunkFrame& f) { f.setCloud(inputs_[i].cloud); }),
        options_(options) {}

  std::size_t size() const override { return inputs_.size(); }
  std::string name(std::size_t i) const override { return inputs_.at(i).name; }
  bool hasTruth(std::size_t i) const override { return inputs_.at(i).truth.has_value(); }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) override { inputs_.at(i).truth = truth; }

  nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) override {
    nlohmann::json results = slots_.run(i, trunkPipeline(), params, repeat, cancel, trunkResultsJson);
    lastParams_ = params;
    return results;
  }

  std::optional<Evaluation> evaluate(std::size_t i, double matchRadius) const override {
    if (!slots_.ran(i) || !inputs_[i].truth) return std::nullopt;
    TrunkEvalOptions o = options_;
    o.matchRadius = matchRadius;
    return Evaluation(evaluateTrunks(acceptedTrunks(slots_.ranFrame(i)), *inputs_[i].truth, o));
  }

  void dumpImages(std::size_t i, const std::string& dir) const override {
    if (!slots_.ran(i)) return;
    std::filesystem::create_directories(dir);
    const TrunkFrame& f = slots_.ranFrame(i);
    const auto& truth = inputs_[i].truth;
    const std::string stem = dir + "/" + std::filesystem::path(inputs_[i].name).stem().string();
    writeTrunkPictures(f, stem, truth ? &*truth : nullptr, SelectionParams::bindings().read(lastParams_).kO);
  }

  std::unique_ptr<FrameSet> clone() const override { return std::make_unique<TrunkFrameSet>(inputs_, options_); }

  void release(std::size_t i) override { slots_.release(i); }

 private:
  std::vector<TrunkBatchInput> inputs_;
  FrameSlots<TrunkFrame> slots_;
  TrunkEvalOptions options_;
  ParamSet lastParams_;
};

class TrunkInterface : public PipelineInterface {
 public:
  std::string id() const override { return "trunks"; }
  std::string title() const override { return "Trunks from shadows"; }
  std::string paper() const override {
    return "Durand-Petiteville et al., \"Tree detection with low-cost 3D sensors for autonomous navigation in "
           "orchards\", IEEE RA-L 2018";
  }
  std::string inputs() const override { return "point clouds (.pcd .ply .xyz .txt .csv .las)"; }
  const ParamSpecList& paramSpecs() const override { return trunkPipeline().paramSpecs(); }
  std::vector<StageInfo> stages() const override { return stageInfos(trunkPipeline()); }

  bool acceptsFrame(const std::string& path) const override {
    namespace fs = std::filesystem;
    std::string ext = fs::path(path).extension().string(), stem = fs::path(path).stem().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (stem.size() >= 6 && stem.compare(stem.size() - 6, 6, ".truth") == 0) return false;
    const auto& clouds = supportedCloudExtensions();
    return std::find(clouds.begin(), clouds.end(), ext) != clouds.end();
  }

  std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* filesRead,
                                 std::vector<std::string>* skipped) const override {
    return trunkFrameSet(loadEachFrame(frames, skipped, [&](const FrameFiles& f) {
      for (const auto& [key, value] : f.companions)
        if (!value.empty()) throw Error(f.frame + ": the trunk pipeline takes no --" + key + " file");
      TrunkBatchInput in{f.frame, std::make_shared<PointCloud>(loadCloud(f.frame)), std::nullopt};
      if (filesRead) filesRead->push_back(f.frame);
      std::error_code ec;
      if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) {
        in.truth = loadFrameTruth(f.truth);
        if (filesRead) filesRead->push_back(f.truth);
      }
      return in;
    }));
  }

  std::string resultSummary(const nlohmann::json& r) const override {
    int trees = 0;
    for (const auto& d : r["detections"]) trees += d["accepted"].get<bool>();
    return std::to_string(trees) + " trees, " + std::to_string(r["detections"].size()) + " candidates";
  }

  double defaultMatchRadius() const override { return TrunkEvalOptions{}.matchRadius; }
  std::string evaluationTitle() const override { return "Tree detection performance"; }
  void accumulate(Evaluation& total, const Evaluation& frame) const override {
    // An empty total adopts the band layout (and keeps no frame's indices).
    if (!total.has_value()) total = TrunkEvaluation{};
    std::any_cast<TrunkEvaluation&>(total).accumulate(typed(frame));
  }
  EvaluationText evaluationText(const Evaluation& e) const override { return orchard::evaluationText(typed(e)); }
  std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const override {
    return orchard::evaluationMarkdown(typed(e), title);
  }
  MetricList metrics(const Evaluation& e) const override { return trunkMetrics(typed(e)); }
  Evaluation scoreResults(const nlohmann::json& frame, const FrameTruth& truth, double matchRadius) const override {
    std::vector<DetectedTrunk> dets;
    for (const auto& d : frame.at("detections"))
      if (d.at("accepted").get<bool>()) dets.push_back({d.at("x").get<double>(), d.at("y").get<double>()});
    TrunkEvalOptions o;
    o.matchRadius = matchRadius;
    return evaluateTrunks(dets, truth, o);
  }

  std::string sweepCsv(const std::string& key, const std::vector<orchard::SweepPoint>& points) const override {
    return trunks::sweepCsv(key, typedPoints(points));
  }
  int bestSweepPoint(const std::vector<orchard::SweepPoint>& points) const override {
    return trunks::bestSweepPoint(typedPoints(points));
  }
  std::string bestSweepText(const orchard::SweepPoint& p) const override {
    std::ostringstream s;
    s << "Total F1 " << f1Score(typed(p.evaluation).bands.back());
    return s.str();
  }
  std::pair<MetricRef, MetricRef> tradeOff() const override { return {{"Total", "recall"}, {"Total", "precision"}}; }
  MetricRef sweepScore() const override { return {"Total", "f1"}; }  // bestSweepPoint's
  std::string defaultSweepKey() const override {
    return SelectionParams::bindings().keyOf(&SelectionParams::tO);  // T_O: the paper's one threshold
  }

  std::vector<SceneWriter> scenes() const override { return {orchardSceneWriter()}; }

  void readTruth(const JsonFields& root, long long version, FrameTruth& truth) const override {
    readTrunkTruths(root, version, truth);
  }
  void writeTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) const override {
    writeTrunkTruths(truth, root, origin);
  }
  void roundTruth(FrameTruth& truth) const override {
    for (TrunkTruth& t : truth.trunks) {
      t.x = roundedForJson(t.x, kMetreDecimals);
      t.y = roundedForJson(t.y, kMetreDecimals);
      t.diameter = roundedForJson(t.diameter, kDiameterDecimals);
    }
  }

  void demo(const DemoRequest& r, std::ostream& out) const override {
    const std::vector<std::string> layouts =
        r.scenes.empty() ? std::vector<std::string>{"plum-winter", "plum-spring", "walnut-spring", "almond-spring"}
                         : r.scenes;
    for (const auto& name : layouts) {
      std::vector<TrunkBatchInput> inputs;
      for (double yaw : {0.0, 35.0, -35.0, 90.0, -90.0}) {
        OrchardSceneOptions scene;
        scene.layout = orchardLayout(name);
        scene.seed = r.sceneSeed;
        scene.cameraYawDeg = yaw;
        SyntheticFrame frame = renderOrchard(scene);
        std::ostringstream id;
        id << name << "-yaw" << yaw;
        if (!r.outDir.empty()) {
          std::filesystem::create_directories(r.outDir);
          saveCloud(frame.cloud, r.outDir + "/" + id.str() + ".pcd");
          saveFrameTruth(frame.truth, r.outDir + "/" + id.str() + ".truth.json");
        }
        inputs.push_back({id.str(), std::make_shared<PointCloud>(std::move(frame.cloud)), frame.truth});
      }
      auto frames = trunkFrameSet(std::move(inputs));
      const BatchResult result = runBatch(*this, *frames, r.params, 1, defaultMatchRadius());
      double ms = 0;
      for (const auto& f : result.frames) ms += f.results["timings_ms"]["total"].get<double>();
      out << evaluationMarkdown(*result.total, name + " (seed " + std::to_string(r.sceneSeed) + ", 5 views)")
          << "Mean pipeline time per frame: " << ms / result.frames.size() << " ms\n\n";
    }
  }

 private:
  static std::vector<trunks::SweepPoint> typedPoints(const std::vector<orchard::SweepPoint>& points) {
    std::vector<trunks::SweepPoint> out;
    for (const auto& p : points)
      out.push_back({p.value, p.evaluation.has_value() ? typed(p.evaluation) : TrunkEvaluation{}});
    return out;
  }
};

}  // namespace

std::unique_ptr<FrameSet> trunkFrameSet(std::vector<TrunkBatchInput> inputs, const TrunkEvalOptions& options) {
  return std::make_unique<TrunkFrameSet>(std::move(inputs), options);
}

std::unique_ptr<PipelineInterface> makeTrunkPipelineInterface() { return std::make_unique<TrunkInterface>(); }

const PipelineInterface& trunkInterface() {
  static const TrunkInterface pipeline;
  return pipeline;
}

}  // namespace orchard::trunks
