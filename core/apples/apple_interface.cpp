#include "apples/apple_interface.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "annotation/frame_truth.h"
#include "apples/apple_clustering.h"
#include "apples/apple_sweep.h"
#include "apples/grap_truth.h"
#include "apples/apple_inputs.h"
#include "apples/apple_overlay.h"
#include "apples/apple_scenes.h"
#include "apples/apple_truth_json.h"
#include "framework/errors.h"
#include "framework/frame_slots.h"
#include "synth/apple_camera.h"

namespace orchard::apples {
namespace {

const AppleEvaluation& typed(const Evaluation& e) { return std::any_cast<const AppleEvaluation&>(e); }

// The paper's Table 1/2 figures per visibility group, for panels and sweeps.
MetricList appleMetrics(const AppleEvaluation& e) {
  using B = Metric::Better;
  MetricList out;
  for (const AppleGroupStats& g : e.groups) {
    const std::string found = std::to_string(g.truePositives) + " / " + std::to_string(g.truths);
    out.push_back({g.name, "tpr", "TPR", g.tpr(), B::Higher, true, ""});
    out.push_back({g.name, "truths", "Found / apples", static_cast<double>(g.truths), B::Neither, false, found});
    out.push_back({g.name, "dd_mean_mm", "Δd mean (mm)", mean(g.dd) * 1000, B::Neither, false, ""});
    out.push_back({g.name, "dd_std_mm", "Δd std (mm)", correctedStd(g.dd) * 1000, B::Lower, false, ""});
  }
  // The false-positive rate is the paper's, over all apples of the scene.
  out.push_back({e.all().name, "fpr", "FPR", e.fpr(), B::Lower, true, ""});
  return out;
}

class AppleFrameSet : public FrameSet {
 public:
  AppleFrameSet(std::vector<AppleBatchInput> inputs, const AppleEvalOptions& options)
      : inputs_(std::move(inputs)),
        slots_(inputs_.size(), [this](std::size_t i, AppleFrame& f) { inputs_[i].frame.applyTo(f); }),
        options_(options) {}

  std::size_t size() const override { return inputs_.size(); }
  std::string name(std::size_t i) const override { return inputs_.at(i).name; }
  bool hasTruth(std::size_t i) const override { return inputs_.at(i).truth.has_value(); }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) override {
    AppleBatchInput& in = inputs_.at(i);
    in.truth.reset();
    in.truthExhaustive = true;
    if (!truth) return;
    in.truth = truth->apples;
    in.truthExhaustive = truth->exhaustive;
  }

  nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) override {
    return slots_.run(i, applePipeline(), params, repeat, cancel, appleResultsJson);
  }

  std::optional<Evaluation> evaluate(std::size_t i, double matchRadius) const override {
    if (!slots_.ran(i) || !inputs_[i].truth) return std::nullopt;
    AppleEvalOptions o = options_;
    o.matchRadius = matchRadius;
    o.exhaustiveTruth = options_.exhaustiveTruth && inputs_[i].truthExhaustive;
    return Evaluation(evaluateApples(detectedApples(slots_.ranFrame(i)), *inputs_[i].truth, o));
  }

  void dumpImages(std::size_t i, const std::string& dir) const override {
    if (!slots_.ran(i)) return;
    std::filesystem::create_directories(dir);
    const AppleBatchInput& in = inputs_[i];
    const auto e = evaluate(i, AppleEvalOptions{}.matchRadius);
    const cv::Mat img = drawAppleOverlay(slots_.ranFrame(i), in.truth ? &*in.truth : nullptr, e ? &typed(*e) : nullptr);
    const std::string path = dir + "/" + std::filesystem::path(in.name).stem().string() + "_apples.png";
    if (img.empty()) {
      std::cerr << in.name << ": no colour image to draw (unorganized cloud); " << path << " not written\n";
      return;
    }
    if (!cv::imwrite(path, img)) throw IoError(path, "cannot write image");
  }

  std::unique_ptr<FrameSet> clone() const override { return std::make_unique<AppleFrameSet>(inputs_, options_); }

  void release(std::size_t i) override { slots_.release(i); }

 private:
  std::vector<AppleBatchInput> inputs_;
  FrameSlots<AppleFrame> slots_;
  AppleEvalOptions options_;
};

class AppleInterface : public PipelineInterface {
 public:
  std::string id() const override { return "apples"; }
  std::string title() const override { return "Red and bicoloured apples in RGB-D"; }
  std::string paper() const override {
    return "\"Detection of red and bicoloured apples on tree with an RGB-D camera\", Biosystems Engineering 2016";
  }
  std::string inputs() const override {
    return "RGB-D frames (colour image + 16-bit depth + intrinsics beside it) or coloured clouds (.pcd .ply)";
  }
  const ParamSpecList& paramSpecs() const override { return applePipeline().paramSpecs(); }
  std::vector<StageInfo> stages() const override { return stageInfos(applePipeline()); }

  // A coloured cloud, or the colour image of an RGB-D frame (its depth image
  // and masks sit beside it and are not frames themselves).
  bool acceptsFrame(const std::string& path) const override {
    namespace fs = std::filesystem;
    auto lower = [](std::string s) {
      std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
      return s;
    };
    const std::string ext = lower(fs::path(path).extension().string()), stem = lower(fs::path(path).stem().string());
    const auto endsWith = [&stem](const std::string& tail) {
      return stem.size() >= tail.size() && stem.compare(stem.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (endsWith(".truth")) return false;
    if (ext == ".pcd" || ext == ".ply") return true;
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") return false;
    for (const char* tail : {"depth", "_depth_u16", "_mask", "_labels"})
      if (endsWith(tail)) return false;
    return true;
  }

  std::vector<CompanionFile> companions() const override {
    return {{"depth", "16-bit depth image, one per frame (default: by the naming rule)", false},
            {"intrinsics", "Intrinsics .json/.yaml/.xml, one for all frames or one per frame (default: by the naming rule)",
             true}};
  }

  std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* filesRead,
                                 std::vector<std::string>* skipped) const override {
    return appleFrameSet(loadEachFrame(frames, skipped, [&](const FrameFiles& f) {
      AppleInputFiles in;
      in.frame = f.frame;
      std::error_code ec;
      if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) in.truth = f.truth;
      in.findTruth = f.findTruth;
      for (const auto& [key, value] : f.companions) {
        if (key == "depth") in.depth = value;
        else if (key == "intrinsics") in.intrinsics = value;
        else if (!value.empty()) throw Error(f.frame + ": the apple pipeline takes no --" + key + " file");
      }
      return loadAppleInput(in, filesRead);
    }));
  }

  std::string resultSummary(const nlohmann::json& r) const override {
    return std::to_string(r["apples"].size()) + " apples";
  }

  double defaultMatchRadius() const override { return AppleEvalOptions{}.matchRadius; }
  std::string evaluationTitle() const override { return "Apple detection performance"; }
  void accumulate(Evaluation& total, const Evaluation& frame) const override {
    if (!total.has_value()) {
      AppleEvaluation first = typed(frame);
      first.matches.clear();  // a total keeps no frame's indices
      first.falsePositiveIndices.clear();
      first.missed.clear();
      total = std::move(first);
      return;
    }
    std::any_cast<AppleEvaluation&>(total).accumulate(typed(frame));
  }
  EvaluationText evaluationText(const Evaluation& e) const override {
    const AppleEvaluation& a = typed(e);
    return {appleEvaluationMarkdown(a, ""), appleEvaluationCsv(a), nlohmann::json::parse(appleEvaluationJson(a))};
  }
  std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const override {
    return appleEvaluationMarkdown(typed(e), title);
  }
  MetricList metrics(const Evaluation& e) const override { return appleMetrics(typed(e)); }
  // A results file's apples (`run --out`, `merge`) against a sidecar, as the
  // frame set scores a run (the same matching options, a pixel unknown: NaN).
  Evaluation scoreResults(const nlohmann::json& frame, const FrameTruth& truth, double matchRadius) const override {
    const auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    std::vector<DetectedApple> dets;
    for (const auto& a : frame.at("apples"))
      dets.push_back({{a.at("x").get<double>(), a.at("y").get<double>(), a.at("z").get<double>()},
                      a.at("diameter").get<double>(), number(a.value("u", nlohmann::json())),
                      number(a.value("v", nlohmann::json()))});
    AppleEvalOptions o;
    o.matchRadius = matchRadius;
    o.exhaustiveTruth = truth.exhaustive;
    return Evaluation(evaluateApples(dets, truth.apples, o));
  }

  std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) const override {
    return appleSweepCsv(key, typedPoints(points));
  }
  int bestSweepPoint(const std::vector<SweepPoint>& points) const override {
    return bestAppleSweepPoint(typedPoints(points));
  }
  std::string bestSweepText(const SweepPoint& p) const override {
    std::ostringstream s;
    s << "TPR " << typed(p.evaluation).all().tpr();
    return s.str();
  }
  std::pair<MetricRef, MetricRef> tradeOff() const override { return {{"All", "fpr"}, {"All", "tpr"}}; }
  MetricRef sweepScore() const override { return {"All", "tpr"}; }  // bestAppleSweepPoint: TPR - FPR
  std::string defaultSweepKey() const override {
    return ClusteringParams::bindings().keyOf(&ClusteringParams::minSize);  // the paper's noise threshold
  }

  // Apples on the synthetic trees (seeds 1..4, 640x480 Kinect-like camera):
  // Table 1/2 and Table 3 of the paper's layout.
  std::vector<SceneWriter> scenes() const override { return {appleTreeSceneWriter()}; }

  void readTruth(const JsonFields& root, long long version, FrameTruth& truth) const override {
    readAppleTruths(root, truth);
  }
  void writeTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) const override {
    writeAppleTruths(truth, root, origin);
  }
  void roundTruth(FrameTruth& truth) const override {
    for (AppleTruth& a : truth.apples) {
      roundVector3(a.centre, kMetreDecimals);
      a.diameter = roundedForJson(a.diameter, kDiameterDecimals);
      if (a.box)
        for (double* c : {&a.box->u0, &a.box->v0, &a.box->u1, &a.box->v1}) *c = roundedForJson(*c, kPixelDecimals);
    }
  }

  // The GRAP annotations beside a frame: only some fruit are labelled.
  std::optional<FrameTruth> truthBeside(const std::string& framePath, const RgbdFrame* rgbd) const override {
    const GrapTruthFiles grap = findGrapTruthFiles(framePath);
    if (!grap.complete()) return std::nullopt;
    FrameTruth t;
    t.apples = loadGrapTruth(grap, rgbd);
    t.exhaustive = false;
    return t;
  }

  void demo(const DemoRequest& r, std::ostream& out) const override {
    std::vector<AppleBatchInput> inputs;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      AppleTreeOptions tree;
      tree.seed = r.sceneSeed * 1000 + seed;
      SyntheticAppleFrame f = renderAppleTree(tree);
      AppleBatchInput in;
      in.name = "apple-tree-" + std::to_string(tree.seed);
      in.frame.rgbd = std::make_shared<const RgbdFrame>(std::move(f.frame));
      in.truth = std::move(f.truth);
      inputs.push_back(std::move(in));
    }
    auto frames = appleFrameSet(std::move(inputs));
    const BatchResult result = runBatch(*this, *frames, r.params, 1, defaultMatchRadius());
    double ms = 0;
    for (const auto& f : result.frames) ms += f.results["timings_ms"]["total"].get<double>();
    out << evaluationMarkdown(*result.total, "Synthetic apple trees (4 frames, 640x480; green "
                                             "apples are not red: the paper's filter drops them)")
        << "Mean pipeline time per frame: " << ms / result.frames.size() << " ms\n\n";
  }

 private:
  static std::vector<AppleSweepPoint> typedPoints(const std::vector<SweepPoint>& points) {
    std::vector<AppleSweepPoint> out;
    for (const auto& p : points) out.push_back({p.value, p.evaluation.has_value() ? typed(p.evaluation) : AppleEvaluation{}});
    return out;
  }
};

}  // namespace

std::unique_ptr<FrameSet> appleFrameSet(std::vector<AppleBatchInput> inputs, const AppleEvalOptions& options) {
  return std::make_unique<AppleFrameSet>(std::move(inputs), options);
}

std::unique_ptr<PipelineInterface> makeApplePipelineInterface() { return std::make_unique<AppleInterface>(); }

const PipelineInterface& appleInterface() {
  static const AppleInterface pipeline;
  return pipeline;
}

}  // namespace orchard::apples
