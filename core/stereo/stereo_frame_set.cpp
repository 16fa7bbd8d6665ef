// The stereo pipeline's frames behind FrameSet: each frame keeps its typed
// stage cache, its truth images and the annotation the GUI edits.
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation/frame_truth.h"
#include "framework/image_file.h"
#include "framework/errors.h"
#include "framework/frame_slots.h"
#include "io/cloud_io.h"
#include "io/disparity_io.h"
#include "stereo/stereo_calibration.h"
#include "stereo/stereo_eval.h"
#include "stereo/stereo_interface.h"
#include "stereo/stereo_pipeline.h"

namespace orchard::stereo {

cv::Mat disparityPicture(const cv::Mat& d, int range) {
  cv::Mat scaled;
  d.convertTo(scaled, CV_8U, 255.0 / std::max(1, range));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar::all(0), d != d);
  return colour;
}

namespace {

class StereoFrameSet : public FrameSet {
 public:
  explicit StereoFrameSet(std::vector<std::shared_ptr<const StereoInput>> inputs)
      : inputs_(std::move(inputs)), slots_(inputs_.size(), [this](std::size_t i, StereoFrame& f) { f.setInput(inputs_[i]); }) {
    for (const auto& in : inputs_) truths_.push_back(in->truth);
  }

  std::size_t size() const override { return inputs_.size(); }
  std::string name(std::size_t i) const override { return inputs_.at(i)->name; }
  bool hasTruth(std::size_t i) const override { return truths_.at(i).any(); }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) override {
    truths_.at(i) = inputs_[i]->truth;
    if (truth) applyAnnotation(truths_[i], *truth);
  }

  nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) override {
    return slots_.run(i, stereoPipeline(), params, repeat, cancel, stereoResultsJson);
  }

  std::optional<Evaluation> evaluate(std::size_t i, double matchRadius) const override {
    if (!slots_.ran(i) || !truths_[i].any()) return std::nullopt;
    StereoEvalOptions o;
    o.delta = matchRadius;  // the pipeline's "match radius" is Eq. 12's delta, px
    return Evaluation(evaluateStereo(slots_.ranFrame(i), truths_[i], o));
  }

  void dumpImages(std::size_t i, const std::string& dir) const override {
    if (!slots_.ran(i)) return;
    std::filesystem::create_directories(dir);
    const StereoFrame& f = slots_.ranFrame(i);
    const std::string stem = (std::filesystem::path(dir) / std::filesystem::path(name(i)).stem()).string();
    for (int side = 0; side < 2; ++side) {
      const std::string s = side == 0 ? "_left" : "_right";
      writePngAtomically(stem + s + "_mask.png", f.seg[side].mask);
      writePngAtomically(stem + s + "_segmented.png", segmentedImage(side == 0 ? f.input->left : f.input->right, f.seg[side].mask));
      if (!f.disparity[side].empty()) writePngAtomically(stem + s + "_disparity.png", disparityPicture(f.disparity[side], f.numDisparities));
    }
  }

  void writeOutput(std::size_t i, const std::string& key, const std::string& path) const override {
    if (!slots_.ran(i)) throw IoError(path, "not written: " + name(i) + " did not run");
    const StereoFrame& f = slots_.ranFrame(i);
    if (key == "mask-out") return writePngAtomically(path, f.seg[0].mask);  // the first image's final mask, 255 = trunk
    if (key == "disparity-out") return writeDisparity(f.disparity[0], path);
    if (key == "points-out") {
      // Every pixel with a disparity, not only the trunk segment's (stage 9):
      // the cloud a chain to the trunk pipeline needs.
      if (!f.input->calibration) throw IoError(path, "not written: " + name(i) + " has no calibration to turn disparity into points");
      return saveCloud(disparityToCloud(f.disparity[0], f.input->left, *f.input->calibration), path);
    }
    FrameSet::writeOutput(i, key, path);
  }

  void release(std::size_t i) override { slots_.release(i); }

  std::unique_ptr<FrameSet> clone() const override {
    auto copy = std::make_unique<StereoFrameSet>(inputs_);
    copy->truths_ = truths_;
    return copy;
  }

 private:
  std::vector<std::shared_ptr<const StereoInput>> inputs_;
  FrameSlots<StereoFrame> slots_;
  std::vector<StereoTruthImages> truths_;
};

}  // namespace

void applyAnnotation(StereoTruthImages& truth, const FrameTruth& annotation) {
  const StereoMaskTruth& a = annotation.stereo;
  const cv::Mat masks[2] = {a.left, a.right};
  const std::optional<double> disparities[2] = {a.leftDisparity, a.rightDisparity};
  for (int side = 0; side < 2; ++side) {
    if (!masks[side].empty()) truth.mask[side] = masks[side] > 127;
    // A typed disparity is the ISCC kind of truth: one value on the trunk.
    if (disparities[side] && !truth.mask[side].empty()) {
      truth.disparity[side] = cv::Mat(truth.mask[side].size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
      truth.disparity[side].setTo(cv::Scalar(*disparities[side]), truth.mask[side]);
      truth.denseDisparity = false;
    }
  }
}

std::unique_ptr<FrameSet> stereoFrameSet(std::vector<std::shared_ptr<const StereoInput>> inputs) {
  return std::make_unique<StereoFrameSet>(std::move(inputs));
}

}  // namespace orchard::stereo
