// The chain's frames, scoring and demo. Its trunk figures are the trunk
// pipeline's (Table II by range band), computed and shown by that pipeline's
// interface; beside them, how far the matcher's disparity is from the truth
// where the frame has it (Middlebury bad pixels, KITTI D1).
#include "stereo_trunks/stereo_trunks_interface.h"

#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "annotation/frame_truth.h"
#include "eval/metrics_export.h"
#include "framework/errors.h"
#include "framework/frame_slots.h"
#include "framework/image_file.h"
#include "stereo/disparity_metrics.h"
#include "stereo/stereo_files.h"
#include "stereo/stereo_interface.h"
#include "stereo_trunks/stereo_trunks_pipeline.h"
#include "synth/stereo_orchard.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_interface.h"
#include "trunks/trunk_overlay.h"

namespace orchard::stereo_trunks {
namespace {

const PipelineInterface& trunkPart() { return trunks::trunkInterface(); }

// Bad-pixel counts over the pixels with a true disparity (holes count as bad).
struct DisparityCounts {
  long long pixels = 0;
  double bad1 = 0, bad2 = 0, d1 = 0;  // pixels
  void add(const DisparityCounts& o) {
    pixels += o.pixels;
    bad1 += o.bad1, bad2 += o.bad2, d1 += o.d1;
  }
  double rate(double bad) const { return pixels > 0 ? bad / static_cast<double>(pixels) : std::nan(""); }
};

struct ChainEvaluation {
  Evaluation trunks;  // trunks::TrunkEvaluation, read by the trunk interface
  DisparityCounts disparity;
  std::string matcher;
};
const ChainEvaluation& typed(const Evaluation& e) { return std::any_cast<const ChainEvaluation&>(e); }

std::string disparityLine(const ChainEvaluation& e) {
  const DisparityCounts& d = e.disparity;
  if (d.pixels == 0) return "Disparity: no true disparity beside these frames.\n";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "Disparity (" << e.matcher << ", " << d.pixels
    << " pixels with truth, holes bad): bad 1 px " << 100 * d.rate(d.bad1) << " %, bad 2 px "
    << 100 * d.rate(d.bad2) << " %, D1 " << 100 * d.rate(d.d1) << " %\n";
  return s.str();
}

class ChainFrameSet : public FrameSet {
 public:
  struct Input {
    std::shared_ptr<const stereo::StereoInput> stereo;
    std::optional<FrameTruth> truth;  // its trunks
  };
  explicit ChainFrameSet(std::vector<Input> inputs)
      : inputs_(std::move(inputs)), slots_(inputs_.size(), [this](std::size_t i, ChainFrame& f) { f.setInput(inputs_[i].stereo); }) {}

  std::size_t size() const override { return inputs_.size(); }
  std::string name(std::size_t i) const override { return inputs_.at(i).stereo->name; }
  bool hasTruth(std::size_t i) const override { return inputs_.at(i).truth.has_value(); }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) override { inputs_.at(i).truth = truth; }

  nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) override {
    lastParams_ = params;
    return slots_.run(i, stereoTrunksPipeline(), params, repeat, cancel, chainResultsJson);
  }

  std::optional<Evaluation> evaluate(std::size_t i, double matchRadius) const override {
    if (!slots_.ran(i) || !inputs_[i].truth) return std::nullopt;
    const ChainFrame& f = slots_.ranFrame(i);
    return evaluateChain(trunks::acceptedTrunks(f.trunk), *inputs_[i].truth, matchRadius, f.stereo.disparity[0],
                         f.input->truth.disparity[0], f.stereo.matcher);
  }

  // The matcher's disparity, then the trunk pipeline's pictures of the
  // cloud made from it.
  void dumpImages(std::size_t i, const std::string& dir) const override {
    if (!slots_.ran(i)) return;
    std::filesystem::create_directories(dir);
    const ChainFrame& f = slots_.ranFrame(i);
    const std::string stem = (std::filesystem::path(dir) / std::filesystem::path(name(i)).stem()).string();
    writePngAtomically(stem + "_disparity.png", stereo::disparityPicture(f.stereo.disparity[0], f.stereo.numDisparities));
    const auto& truth = inputs_[i].truth;
    trunks::writeTrunkPictures(f.trunk, stem, truth ? &*truth : nullptr,
                               trunks::SelectionParams::bindings().read(lastParams_).kO);
  }

  void writeOutput(std::size_t i, const std::string& key, const std::string& path) const override {
    if (!slots_.ran(i)) throw IoError(path, "not written: " + name(i) + " did not run");
    FrameSet::writeOutput(i, key, path);
  }

  void release(std::size_t i) override { slots_.release(i); }
  std::unique_ptr<FrameSet> clone() const override { return std::make_unique<ChainFrameSet>(inputs_); }

 private:
  std::vector<Input> inputs_;
  FrameSlots<ChainFrame> slots_;
  ParamSet lastParams_;  // of the last run, for the pictures' K_O
};

class StereoTrunksInterface : public PipelineInterface {
 public:
  std::string id() const override { return "stereo-trunks"; }
  std::string title() const override { return "Trunks from a stereo pair (matcher, cloud, shadows)"; }
  std::string paper() const override {
    return "the ISCC 2019 paper's matchers feeding the RA-L 2018 trunk detector";
  }
  std::string inputs() const override {
    return "stereo pairs with a calibration (as the stereo pipeline reads them; trunks in the sidecar)";
  }
  const ParamSpecList& paramSpecs() const override { return stereoTrunksPipeline().paramSpecs(); }
  std::vector<StageInfo> stages() const override { return stageInfos(stereoTrunksPipeline()); }
  // The stereo pipeline, registered first, is the one inferred from a pair;
  // this one is asked for by name.
  bool acceptsFrame(const std::string& path) const override { return stereo::firstImageLayout(path).has_value(); }
  // As the stereo pipeline's: a pair opened while the chain is shown stays there.
  bool claimsFrame(const std::string& path) const override { return acceptsFrame(path); }
  // Reads a pair as the stereo pipeline does.
  std::any openFrame(const std::string& path) const override {
    return std::shared_ptr<const stereo::StereoInput>(std::make_shared<stereo::StereoInput>(stereo::loadStereoInput(path)));
  }
  // Scores a results JSON's trunks (no disparity: the results hold none).
  Evaluation scoreResults(const nlohmann::json& frame, const FrameTruth& truth, double matchRadius) const override {
    std::vector<DetectedTrunk> accepted;
    for (const auto& d : frame.at("detections"))
      if (d.at("accepted").get<bool>()) accepted.push_back({d.at("x").get<double>(), d.at("y").get<double>()});
    return evaluateChain(accepted, truth, matchRadius, {}, {}, frame.value("matcher", std::string()));
  }
  std::vector<CompanionFile> companions() const override { return stereo::stereoCompanions(); }
  std::vector<std::string> optionParams() const override { return {"matcher", "num_disparities"}; }

  std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* filesRead,
                                 std::vector<std::string>* skipped) const override {
    std::vector<ChainFrameSet::Input> inputs;
    for (auto& in : loadEachFrame(stereo::pairUp(frames), skipped, [&](const FrameFiles& f) {
           ChainFrameSet::Input input{stereo::loadStereoFrame(f, filesRead), std::nullopt};
           std::error_code ec;
           if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) input.truth = loadFrameTruth(f.truth);
           return input;
         }))
      inputs.push_back(std::move(in));
    return std::make_unique<ChainFrameSet>(std::move(inputs));
  }

  std::string resultSummary(const nlohmann::json& r) const override {
    return trunkPart().resultSummary(r) + "; " + r["matcher"].get<std::string>() + ", " +
           std::to_string(r["cloud_points"].get<long long>()) + " points";
  }

  double defaultMatchRadius() const override { return trunkPart().defaultMatchRadius(); }
  std::string evaluationTitle() const override { return trunkPart().evaluationTitle(); }
  void accumulate(Evaluation& total, const Evaluation& frame) const override {
    if (!total.has_value()) {
      total = typed(frame);
      return;
    }
    auto& t = std::any_cast<ChainEvaluation&>(total);
    trunkPart().accumulate(t.trunks, typed(frame).trunks);
    t.disparity.add(typed(frame).disparity);
  }
  EvaluationText evaluationText(const Evaluation& e) const override {
    const ChainEvaluation& c = typed(e);
    EvaluationText t = trunkPart().evaluationText(c.trunks);
    t.markdown += "\n" + disparityLine(c);
    t.json["disparity"] = {{"matcher", c.matcher},
                           {"pixels", c.disparity.pixels},
                           {"bad1", c.disparity.rate(c.disparity.bad1)},
                           {"bad2", c.disparity.rate(c.disparity.bad2)},
                           {"d1", c.disparity.rate(c.disparity.d1)}};
    return t;
  }
  std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const override {
    return trunkPart().evaluationMarkdown(typed(e).trunks, title) + "\n" + disparityLine(typed(e));
  }
  MetricList metrics(const Evaluation& e) const override {
    const ChainEvaluation& c = typed(e);
    MetricList out = trunkPart().metrics(c.trunks);
    using B = Metric::Better;
    const DisparityCounts& d = c.disparity;
    out.push_back({"Disparity", "bad1", "Bad 1 px", d.rate(d.bad1), B::Lower, true, ""});
    out.push_back({"Disparity", "bad2", "Bad 2 px", d.rate(d.bad2), B::Lower, true, ""});
    out.push_back({"Disparity", "d1", "D1", d.rate(d.d1), B::Lower, true, ""});
    return out;
  }

  // Sweeps score the trunks, as the trunk pipeline does.
  std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) const override {
    return trunkPart().sweepCsv(key, trunkPoints(points));
  }
  int bestSweepPoint(const std::vector<SweepPoint>& points) const override {
    return trunkPart().bestSweepPoint(trunkPoints(points));
  }
  std::string bestSweepText(const SweepPoint& p) const override {
    return trunkPart().bestSweepText(trunkPoints({p}).front());
  }
  std::pair<MetricRef, MetricRef> tradeOff() const override { return trunkPart().tradeOff(); }
  MetricRef sweepScore() const override { return trunkPart().sweepScore(); }
  std::string defaultSweepKey() const override { return trunkPart().defaultSweepKey(); }

  // Rendered stereo orchards (the ZED rig), each run through the chain.
  void demo(const DemoRequest& r, std::ostream& out) const override {
    const std::vector<std::string> layouts =
        r.scenes.empty() ? std::vector<std::string>{"plum-winter", "walnut-spring"} : r.scenes;
    const std::filesystem::path dir = r.outDir.empty() ? std::filesystem::temp_directory_path() /
                                                             ("orchardlab-stereo-trunks-demo-" + std::to_string(r.sceneSeed))
                                                       : std::filesystem::path(r.outDir);
    std::vector<FrameFiles> frames;
    for (const std::string& name : layouts) {
      OrchardSceneOptions scene;
      scene.layout = orchardLayout(name);
      scene.seed = r.sceneSeed;
      const std::string left = writeStereoOrchard(renderStereoOrchard(scene, StereoRig::zed()), (dir / name).string());
      frames.push_back({left, sidecarPathFor(left), true, {}});
    }
    auto set = load(frames, nullptr, nullptr);
    const BatchResult result = runBatch(*this, *set, r.params, 1, defaultMatchRadius());
    out << evaluationMarkdown(*result.total, "Rendered stereo orchards (seed " + std::to_string(r.sceneSeed) + ", " +
                                                 r.params.choice("matcher") + ")")
        << "Pairs and truth in " << dir.string() << "\n";
  }

 private:
  static std::vector<SweepPoint> trunkPoints(const std::vector<SweepPoint>& points) {
    std::vector<SweepPoint> out;
    for (const auto& p : points) out.push_back({p.value, p.evaluation.has_value() ? typed(p.evaluation).trunks : Evaluation()});
    return out;
  }
};

}  // namespace

Evaluation evaluateChain(const std::vector<DetectedTrunk>& accepted, const FrameTruth& truth, double matchRadius,
                         const cv::Mat& disparity, const cv::Mat& trueDisparity, const std::string& matcher) {
  TrunkEvalOptions o;
  o.matchRadius = matchRadius;
  ChainEvaluation e;
  e.trunks = Evaluation(evaluateTrunks(accepted, truth, o));
  e.matcher = matcher;
  if (!trueDisparity.empty() && !disparity.empty()) {
    const stereo::BadPixels b1 = stereo::middleburyBadPixels(disparity, trueDisparity, 1.0);
    const stereo::BadPixels b2 = stereo::middleburyBadPixels(disparity, trueDisparity, 2.0);
    const stereo::BadPixels k = stereo::kittiD1(disparity, trueDisparity);
    e.disparity.pixels = b1.pixels;
    e.disparity.bad1 = b1.percent / 100 * static_cast<double>(b1.pixels);
    e.disparity.bad2 = b2.percent / 100 * static_cast<double>(b2.pixels);
    e.disparity.d1 = k.percent / 100 * static_cast<double>(k.pixels);
  }
  return Evaluation(std::move(e));
}

std::unique_ptr<PipelineInterface> makeStereoTrunksPipelineInterface() {
  return std::make_unique<StereoTrunksInterface>();
}

}  // namespace orchard::stereo_trunks
