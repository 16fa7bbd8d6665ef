#include "stereo/stereo_interface.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "annotation/frame_truth.h"
#include "framework/errors.h"
#include "stereo/stereo_eval.h"
#include "stereo/stereo_files.h"
#include "stereo/stereo_pipeline.h"
#include "stereo/stereo_scenes.h"
#include "stereo/stereo_score_columns.h"
#include "stereo/stereo_truth_json.h"

namespace orchard::stereo {
namespace {

const StereoEvaluation& typed(const Evaluation& e) { return std::any_cast<const StereoEvaluation&>(e); }

const char* groupOf(int side) { return side == 0 ? "Left" : side == 1 ? "Right" : "Both"; }

MetricList stereoMetrics(const StereoEvaluation& e) {
  MetricList out;
  for (int side : {0, 1, -1})
    for (const ScoreColumn& c : stereoScoreColumns()) {
      if (e.count(side, c.get) == 0) continue;
      out.push_back({groupOf(side), c.key, c.label, e.mean(side, c.get), c.better, c.fraction, ""});
    }
  return out;
}

// A sweep's best point: the highest mean accuracy of the masks; without
// masks, the lowest full-image bad-pixel rate, else the lowest Table III one.
double sweepValue(const StereoEvaluation& e, bool& higherBetter) {
  const auto& cols = stereoScoreColumns();
  for (const char* key : {"acc", "bad1_nonocc", "bad1_all", "bad_all"}) {
    const auto c = std::find_if(cols.begin(), cols.end(), [&](const ScoreColumn& s) { return s.key == key; });
    if (e.count(-1, c->get) > 0) {
      higherBetter = c->better == Metric::Better::Higher;
      return e.mean(-1, c->get);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<FrameFiles> pairUp(const std::vector<FrameFiles>& frames) {
  std::vector<FrameFiles> out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameFiles f = frames[i];
    if (i + 1 < frames.size() && !firstImageLayout(frames[i + 1].frame) && f.companions["right"].empty()) {
      f.companions["right"] = frames[i + 1].frame;
      ++i;
    }
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<CompanionFile> stereoCompanions() {
  return {{"right", "The right image of each pair (default: by the naming rule, or the file after LEFT)", false},
          {"calib", "Stereo calibration (OpenCV YAML/XML, KITTI calib text, Middlebury calib.txt); one for all "
                    "pairs or one per pair (default: beside the images)",
           true}};
}

std::shared_ptr<const StereoInput> loadStereoFrame(const FrameFiles& f, std::vector<std::string>* filesRead) {
  std::string right, calib;
  for (const auto& [key, value] : f.companions) {
    if (key == "right") right = value;
    else if (key == "calib") calib = value;
    else if (!value.empty()) throw Error(f.frame + ": a stereo frame takes no --" + key + " file");
  }
  auto in = std::make_shared<StereoInput>(loadStereoInput(f.frame, right, calib, f.findTruth, filesRead));
  std::error_code ec;
  if (!f.truth.empty() && std::filesystem::exists(f.truth, ec)) {
    applyAnnotation(in->truth, loadFrameTruth(f.truth));
    if (filesRead) filesRead->push_back(f.truth);
  }
  return in;
}

namespace {

class StereoInterface : public PipelineInterface {
 public:
  std::string id() const override { return "stereo"; }
  std::string title() const override { return "Trunks in stereo images"; }
  std::string paper() const override {
    return "\"Trunk Detection and Tree Disparity Calculation in Uncontrolled Environments\", IEEE ISCC 2019";
  }
  std::string inputs() const override {
    return "stereo pairs: the left image (X_ref, ...left..., im2, X_image_02, im0, image_2/N_10) with its partner "
           "beside it, or LEFT RIGHT; optional calibration (OpenCV YAML/XML, KITTI, Middlebury calib.txt)";
  }
  const ParamSpecList& paramSpecs() const override { return stereoPipeline().paramSpecs(); }
  std::vector<StageInfo> stages() const override { return stageInfos(stereoPipeline()); }
  bool acceptsFrame(const std::string& path) const override { return firstImageLayout(path).has_value(); }
  // X_ref.png, im2.png, ...left...: the apple pipeline would take them as
  // colour images without depth.
  bool claimsFrame(const std::string& path) const override { return acceptsFrame(path); }
  std::vector<CompanionFile> companions() const override { return stereoCompanions(); }
  std::vector<OutputFile> outputs() const override {
    return {{"mask-out", "Write the first image's final trunk mask (PNG, 255 = trunk), one per frame"},
            {"disparity-out", "Write the first image's disparity (.pfm in px, or .png 16-bit = px x 256, 0 = none)"},
            {"points-out", "Write the points of the first image's whole disparity (organized cloud, body frame: "
                           "x forward, y left, z up; needs a calibration; with --full, the scene the trunk "
                           "pipeline takes)"}};
  }
  std::vector<std::string> optionParams() const override { return {"matcher", "full", "num_disparities"}; }

  std::unique_ptr<FrameSet> load(const std::vector<FrameFiles>& frames, std::vector<std::string>* filesRead,
                                 std::vector<std::string>* skipped) const override {
    std::vector<std::shared_ptr<const StereoInput>> inputs;
    for (auto& in : loadEachFrame(pairUp(frames), skipped,
                                  [&](const FrameFiles& f) { return loadStereoFrame(f, filesRead); }))
      inputs.push_back(std::move(in));
    return stereoFrameSet(std::move(inputs));
  }

  std::string resultSummary(const nlohmann::json& r) const override {
    std::ostringstream s;
    s << "trunk " << r["images"][0]["trunk_pixels"].get<int>() << " / " << r["images"][1]["trunk_pixels"].get<int>()
      << " px (left / right), " << r["matcher"].get<std::string>();
    const auto& d = r["images"][0]["disparity"];
    if (d.is_object() && !d["median"].is_null()) s << " median disparity " << d["median"].get<double>() << " px";
    return s.str();
  }

  double defaultMatchRadius() const override { return 1; }  // Eq. 12's delta, px
  std::string evaluationTitle() const override { return "Trunk segmentation and disparity (ISCC 2019 tables)"; }
  void accumulate(Evaluation& total, const Evaluation& frame) const override {
    if (!total.has_value()) {
      total = typed(frame);
      return;
    }
    std::any_cast<StereoEvaluation&>(total).accumulate(typed(frame));
  }
  EvaluationText evaluationText(const Evaluation& e) const override {
    return {stereoEvaluationMarkdown(typed(e), ""), stereoEvaluationCsv(typed(e)), stereoEvaluationJson(typed(e))};
  }
  std::string evaluationMarkdown(const Evaluation& e, const std::string& title) const override {
    return stereoEvaluationMarkdown(typed(e), title);
  }
  MetricList metrics(const Evaluation& e) const override { return stereoMetrics(typed(e)); }

  std::string sweepCsv(const std::string& key, const std::vector<SweepPoint>& points) const override {
    std::ostringstream csv;
    csv.precision(10);
    csv << key;
    for (int side : {0, 1})
      for (const ScoreColumn& c : stereoScoreColumns()) csv << "," << (side == 0 ? "left_" : "right_") << c.key;
    csv << "\n";
    const ParamSet defaults = defaultParams();
    for (const SweepPoint& p : points) {
      csv << (defaults.has(key) ? defaults.spec(key).format(p.value) : std::to_string(p.value));
      for (int side : {0, 1})
        for (const ScoreColumn& c : stereoScoreColumns()) {
          const double v = p.evaluation.has_value() ? typed(p.evaluation).mean(side, c.get) : NAN;
          csv << ",";
          if (std::isfinite(v)) csv << v;
        }
      csv << "\n";
    }
    return csv.str();
  }
  int bestSweepPoint(const std::vector<SweepPoint>& points) const override {
    int best = -1;
    double bestValue = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].evaluation.has_value()) continue;
      bool higher = true;
      const double v = sweepValue(typed(points[i].evaluation), higher);
      if (!std::isfinite(v)) continue;
      if (best < 0 || (higher ? v > bestValue : v < bestValue)) best = static_cast<int>(i), bestValue = v;
    }
    return best;
  }
  std::string bestSweepText(const SweepPoint& p) const override {
    bool higher = true;
    std::ostringstream s;
    const double v = sweepValue(typed(p.evaluation), higher);
    s << (higher ? "accuracy " : "bad pixels % ") << v;
    return s.str();
  }
  std::pair<MetricRef, MetricRef> tradeOff() const override { return {{"Both", "fpr"}, {"Both", "tpr"}}; }
  MetricRef sweepScore() const override { return {"Both", "acc"}; }
  std::string defaultSweepKey() const override { return ValleyParams::bindings().keyOf(&ValleyParams::alpha); }

  std::vector<SceneWriter> scenes() const override { return {stereoTrunkSceneWriter()}; }

  void readTruth(const JsonFields& root, long long, FrameTruth& truth) const override { readStereoTruth(root, truth); }
  void writeTruth(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) const override {
    writeStereoTruth(truth, root, origin);
  }
  void roundTruth(FrameTruth& truth) const override {
    // Disparities in pixels, to 0.01 px (the masks are images: nothing to round).
    for (std::optional<double>* d : {&truth.stereo.leftDisparity, &truth.stereo.rightDisparity})
      if (*d) **d = roundedForJson(**d, 2);
  }
  void saveTruthFiles(const FrameTruth& truth, const std::string& sidecarPath) const override {
    saveStereoMasks(truth, sidecarPath);
  }
  std::vector<std::string> truthFilesNamedAfter(const std::string& sidecarPath) const override {
    return {defaultMaskFile(sidecarPath, true), defaultMaskFile(sidecarPath, false)};
  }

  std::any openFrame(const std::string& path) const override {
    return std::shared_ptr<const StereoInput>(std::make_shared<StereoInput>(loadStereoInput(path)));
  }

  // The ISCC masks beside a pair, for the GUI to start annotating from.
  std::optional<FrameTruth> truthBeside(const std::string& framePath, const RgbdFrame*) const override {
    if (!firstImageLayout(framePath)) return std::nullopt;
    try {
      const StereoInput in = loadStereoInput(framePath);
      if (!in.truth.hasMask()) return std::nullopt;
      FrameTruth t;
      t.stereo.left = in.truth.mask[0];
      t.stereo.right = in.truth.mask[1];
      t.source = "masks beside the pair (" + in.files.leftMask + ")";
      return t;
    } catch (const Error&) {
      return std::nullopt;
    }
  }

  void demo(const DemoRequest& r, std::ostream& out) const override {
    std::vector<std::shared_ptr<const StereoInput>> inputs;
    double disparity = 12;
    for (std::uint64_t seed = 1; seed <= 4; ++seed, disparity += 10) {
      StereoTrunkOptions o;
      o.seed = r.sceneSeed * 1000 + seed;
      o.disparity = disparity;
      const SyntheticStereo s = renderStereoTrunk(o);
      auto in = std::make_shared<StereoInput>();
      in->name = "stereo-trunk-" + std::to_string(o.seed);
      in->files.left = in->name + "_ref", in->files.right = in->name + "_tar";
      in->left = in->leftRaw = s.left;
      in->right = in->rightRaw = s.right;
      for (int side = 0; side < 2; ++side) {
        in->truth.mask[side] = s.mask[side];
        in->truth.cutout[side] = s.cutout[side];
        in->truth.disparity[side] = s.disparity[side];
      }
      if (!r.outDir.empty()) writeStereoScene(s, r.outDir, in->name);
      inputs.push_back(std::move(in));
    }
    auto frames = stereoFrameSet(std::move(inputs));
    const BatchResult result = runBatch(*this, *frames, r.params, 1, defaultMatchRadius());
    double ms = 0;
    for (const auto& f : result.frames) ms += f.results["timings_ms"]["total"].get<double>();
    out << evaluationMarkdown(*result.total, "Synthetic stereo trunks (4 pairs, 384x288, trunk disparity 12-42 px)")
        << "Mean pipeline time per pair: " << ms / result.frames.size() << " ms\n\n";
  }
};

}  // namespace

std::unique_ptr<PipelineInterface> makeStereoPipelineInterface() { return std::make_unique<StereoInterface>(); }

const PipelineInterface& stereoInterface() {
  static const StereoInterface pipeline;
  return pipeline;
}

}  // namespace orchard::stereo
