#include "convex/convex_frame_set.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "convex/convex_eval.h"
#include "convex/convex_pipeline.h"
#include "framework/image_file.h"
#include "framework/errors.h"
#include "framework/frame_slots.h"

namespace orchard::convex {
namespace {

// 16-bit: 0 = no segment, segment index + 1 (the CLI's --labels-out).
cv::Mat labels16(const cv::Mat& labels) {
  double most = 0;
  cv::minMaxLoc(labels, nullptr, &most);
  if (most + 1 > 65535) throw Error("more than 65535 segments do not fit a 16-bit label image");
  cv::Mat out;
  labels.convertTo(out, CV_16U, 1, 1);
  return out;
}

class ConvexFrameSet : public FrameSet {
 public:
  explicit ConvexFrameSet(std::vector<ConvexFrameInput> in)
      : in_(std::move(in)), slots_(in_.size(), [this](std::size_t i, ConvexFrame& f) { f.setInput(in_[i].input); }) {}
  std::size_t size() const override { return in_.size(); }
  std::string name(std::size_t i) const override { return in_.at(i).input->name; }
  bool hasTruth(std::size_t i) const override {
    return !in_.at(i).input->labels.empty() ||
           std::any_of(in_[i].marks.begin(), in_[i].marks.end(), [](const FruitMark& m) { return m.category > 0; });
  }
  void setTruth(std::size_t i, const std::optional<FrameTruth>& truth) override {
    in_.at(i).marks = truth ? truth->convexFruit : FruitMarkList{};
  }

  nlohmann::json run(std::size_t i, const ParamSet& params, int repeat, const CancelToken& cancel) override {
    return slots_.run(i, convexPipeline(), params, repeat, cancel, convexResultsJson);
  }

  std::optional<Evaluation> evaluate(std::size_t i, double) const override {
    if (!slots_.ran(i) || !hasTruth(i)) return std::nullopt;
    const ConvexFrame& f = slots_.ranFrame(i);
    ConvexEvaluation e;
    e.frames = 1;
    e.computed = CategoryTable::ofFrame(f.categories);
    e.lccp = CategoryTable::ofFrame(f.lccpCategories);
    e.person = CategoryTable::ofMarks(in_[i].marks);
    return Evaluation(e);
  }

  void dumpImages(std::size_t i, const std::string& dir) const override {
    if (!slots_.ran(i)) return;
    std::filesystem::create_directories(dir);
    const ConvexFrame& f = slots_.ranFrame(i);
    const std::string stem = (std::filesystem::path(dir) / std::filesystem::path(name(i)).stem()).string();
    writePngAtomically(stem + "_segments.png", segmentPicture(f.segmentLabels));
    writePngAtomically(stem + "_mesh.png", meshPicture(f));
    if (!f.lccpLabels.empty()) writePngAtomically(stem + "_lccp.png", segmentPicture(f.lccpLabels));
  }

  void writeOutput(std::size_t i, const std::string& key, const std::string& path) const override {
    if (!slots_.ran(i)) throw IoError(path, "not written: " + name(i) + " did not run");
    if (key == "labels-out") return writePngAtomically(path, labels16(slots_.ranFrame(i).segmentLabels));
    FrameSet::writeOutput(i, key, path);
  }

  void release(std::size_t i) override { slots_.release(i); }
  std::unique_ptr<FrameSet> clone() const override { return std::make_unique<ConvexFrameSet>(in_); }

 private:
  std::vector<ConvexFrameInput> in_;
  FrameSlots<ConvexFrame> slots_;
};

}  // namespace

std::unique_ptr<FrameSet> convexFrameSet(std::vector<ConvexFrameInput> frames) {
  return std::make_unique<ConvexFrameSet>(std::move(frames));
}

cv::Vec3b segmentColour(int s) {
  // Golden-angle hues: neighbouring indices get distant colours; value and
  // saturation vary a little so that hues that come round again differ.
  const double h = std::fmod(s * 137.508, 360.0) / 60, sat = 0.55 + 0.15 * (s % 3), val = 0.95 - 0.1 * (s % 2);
  const double c = val * sat, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = val - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  return {cv::saturate_cast<uchar>(255 * (b + m)), cv::saturate_cast<uchar>(255 * (g + m)),
          cv::saturate_cast<uchar>(255 * (r + m))};
}

cv::Mat segmentPicture(const cv::Mat& labels) {
  cv::Mat out(labels.size(), CV_8UC3, cv::Scalar::all(0));
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u)
      if (const int s = labels.at<int>(v, u); s >= 0) out.at<cv::Vec3b>(v, u) = segmentColour(s);
  return out;
}

cv::Mat meshPicture(const ConvexFrame& f) {
  cv::Mat grey;
  cv::Mat z = f.ranged.z;
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi, nullptr, nullptr, z > 0);
  z.convertTo(grey, CV_8U, hi > lo ? -200.0 / (hi - lo) : 0, hi > lo ? 220.0 + 200.0 * lo / (hi - lo) : 0);
  grey.setTo(0, z <= 0);
  cv::Mat out;
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  const TriangleMesh& m = f.mesh;
  for (int t = 0; t < m.triangles(); ++t) {
    const auto& v = m.tri[static_cast<std::size_t>(t)];
    const cv::Scalar colour = m.kept(t) ? cv::Scalar(255, 255, 255)
                              : m.rejection[static_cast<std::size_t>(t)] == Rejection::Grazing ? cv::Scalar(0, 0, 255)
                                                                                               : cv::Scalar(255, 0, 0);
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector2i a = m.pixel[static_cast<std::size_t>(v[static_cast<std::size_t>(e)])];
      const Eigen::Vector2i b = m.pixel[static_cast<std::size_t>(v[static_cast<std::size_t>((e + 1) % 3)])];
      cv::line(out, {a.x(), a.y()}, {b.x(), b.y()}, colour, 1, cv::LINE_8);
    }
  }
  return out;
}

}  // namespace orchard::convex
