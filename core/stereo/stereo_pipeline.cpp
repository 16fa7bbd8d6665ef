#include "stereo/stereo_pipeline.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "framework/errors.h"
#include "stereo/matchers/stereo_matcher.h"

namespace orchard::stereo {

namespace {
int indexOfMatcher(const std::string& id) {
  const std::vector<std::string> ids = matcherIds();
  return static_cast<int>(std::find(ids.begin(), ids.end(), id) - ids.begin());
}
}  // namespace

const ParamBindings<DisparityParams>& DisparityParams::bindings() {
  const DisparityParams d;
  static const auto b = ParamBindings<DisparityParams>()
      .add(&DisparityParams::matcher,
           // Default gf: the most accurate of the paper's matchers that we have
           // (Middlebury cones, tests/realdata), and real-time on a segment.
           ParamSpec::choice("matcher", "Stereo matcher", matcherIds(), indexOfMatcher("gf"),
                             "Sec. IV-B: the trunk's disparity by one of the compared matchers (fw sw lo bl "
                             "bl-nospatial gf sb, the centre-of-mass constant) or OpenCV's (bm sgbm sgbm-3way "
                             "census-bm census-sgbm). MRPG has no public description complete enough to implement."))
      .add(&DisparityParams::numDisparities,
           ParamSpec::integer("num_disparities", "Disparities searched", d.numDisparities, 0, 1024, "px",
                              "Disparities 0 .. n-1 are searched, n rounded up to a multiple of 16 (OpenCV's matchers "
                              "need it; Middlebury's ndisp). 0: the segments' centroid shift + 16, or width / 8 when "
                              "matching the whole image."))
      .add(&DisparityParams::full, ParamSpec::boolean("full", "Match the whole image", d.full,
                                                      "Compute disparity everywhere, not only on the trunk segment "
                                                      "(to rank matchers on Middlebury or KITTI)."));
  return b;
}

const ParamSpecList& DisparityParams::specs() {
  static const ParamSpecList all = [] {
    ParamSpecList s = bindings().specs();
    const ParamSpecList m = allMatcherParamSpecs();
    s.insert(s.end(), m.begin(), m.end());
    return s;
  }();
  return all;
}

namespace {

double centroidX(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return m.m00 > 0 ? m.m10 / m.m00 : std::numeric_limits<double>::quiet_NaN();
}

// 0 .. max: given, or from the centroid shift of the two segments.
int disparityRange(const StereoFrame& f, const DisparityParams& p) {
  if (p.numDisparities > 0) return 16 * ((p.numDisparities + 15) / 16);
  const int width = f.input->left.cols;
  if (p.full) return numDisparitiesFor(std::max(16, width / 8) - 16);
  const double shift = centroidX(f.seg[0].mask) - centroidX(f.seg[1].mask);
  // Outside [0, width / 2) the segments do not show the same trunk.
  const double guess = std::isfinite(shift) && shift > 0 && shift < width / 2.0 ? shift : width / 8.0;
  return numDisparitiesFor(guess);
}

void runDisparity(StageContext& c, StereoFrame& f) {
  const DisparityParams p = DisparityParams::bindings().read(c.params);
  const MatcherInfo& m = matchers().at(static_cast<std::size_t>(p.matcher));
  f.matcher = m.id;
  f.numDisparities = disparityRange(f, p);
  const cv::Mat none;
  MatchInput left{f.input->left, f.input->right, p.full ? none : f.seg[0].mask, f.seg[1].mask, 0, f.numDisparities};
  MatchInput right{f.input->right, f.input->left, p.full ? none : f.seg[1].mask, f.seg[0].mask, 0, f.numDisparities};
  if (!p.full) {
    // The paper matches I_s (black outside the segment).
    left.reference = segmentedImage(f.input->left, f.seg[0].mask);
    left.target = segmentedImage(f.input->right, f.seg[1].mask);
    right.reference = left.target, right.target = left.reference;
  }
  c.cancel.check();
  f.disparity[0] = matchLeft(m, left, c.params.all());
  c.cancel.check();
  f.disparity[1] = matchRight(m, right, c.params.all());
  const auto valid = [](const cv::Mat& d) { return cv::countNonZero(d == d); };  // NaN != NaN
  c.report.count("disparities searched", f.numDisparities);
  c.report.count("left disparities", valid(f.disparity[0]));
  c.report.count("right disparities", valid(f.disparity[1]));
}

}  // namespace

const ParamSpecList& wholeImageDisparitySpecs() {
  static const ParamSpecList specs = [] {
    ParamSpecList out;
    for (const ParamSpec& p : DisparityParams::specs())
      if (p.key != "full") out.push_back(p);
    return out;
  }();
  return specs;
}

void matchWholeImage(StageContext& c, StereoFrame& f) {
  if (!f.input) throw Error("stereo matching: no stereo pair");
  DisparityParams p;
  p.matcher = indexOfMatcher(c.params.choice("matcher"));
  p.numDisparities = static_cast<int>(c.params.integer("num_disparities"));
  p.full = true;
  const MatcherInfo& m = matchers().at(static_cast<std::size_t>(p.matcher));
  f.matcher = m.id;
  f.numDisparities = disparityRange(f, p);
  c.cancel.check();
  f.disparity[0] = matchLeft(m, MatchInput{f.input->left, f.input->right, {}, {}, 0, f.numDisparities}, c.params.all());
  f.disparity[1] = cv::Mat();
  c.report.count("disparities searched", f.numDisparities);
  c.report.count("left disparities", cv::countNonZero(f.disparity[0] == f.disparity[0]));  // NaN != NaN
}

namespace {

template <class P, void (*Step)(Segmentation&, const P&)>
StageDef<StereoFrame> maskStage(const char* id, const char* label) {
  return {id, label, P::specs(), [](StageContext& c, StereoFrame& f) {
            const P p = P::bindings().read(c.params);
            for (Segmentation& s : f.seg) Step(s, p);
          }};
}
template <class P, void (*Step)(Segmentation&, const cv::Mat&, const P&)>
StageDef<StereoFrame> imageStage(const char* id, const char* label) {
  return {id, label, P::specs(), [](StageContext& c, StereoFrame& f) {
            const P p = P::bindings().read(c.params);
            Step(f.seg[0], f.input->left, p);
            Step(f.seg[1], f.input->right, p);
          }};
}

std::vector<StageDef<StereoFrame>> stages() {
  std::vector<StageDef<StereoFrame>> s;
  s.push_back({"bank", "1: Slices and contrast kernels", ContrastBankParams::specs(), [](StageContext& c, StereoFrame& f) {
                 if (!f.input) throw Error("stereo pipeline: no stereo pair");
                 const ContrastBankParams p = ContrastBankParams::bindings().read(c.params);
                 segmentBank(f.seg[0], f.input->left, p, c.cancel);
                 segmentBank(f.seg[1], f.input->right, p, c.cancel);
                 c.report.count("slices", static_cast<double>(f.seg[0].bands.size()));
               }});
  s.push_back(maskStage<ValleyParams, segmentValleys>("valleys", "2: Valleys to boxes"));
  s.push_back(maskStage<NmsParams, segmentNms>("nms", "3: Non-maximum suppression"));
  s.push_back(imageStage<BrightParams, segmentBright>("bright", "4: Bright points per box"));
  s.push_back(imageStage<MadParams, segmentMad>("mad", "5: MAD test (brightness, greenness)"));
  s.push_back(imageStage<SkyParams, segmentSky>("sky", "6: Sky test"));
  s.push_back({"continuity", "7: Vertical continuity", ContinuityParams::specs(), [](StageContext& c, StereoFrame& f) {
                 const ContinuityParams p = ContinuityParams::bindings().read(c.params);
                 for (Segmentation& seg : f.seg) segmentContinuity(seg, p);
                 c.report.count("left trunk pixels", cv::countNonZero(f.seg[0].mask));
                 c.report.count("right trunk pixels", cv::countNonZero(f.seg[1].mask));
               }});
  s.push_back({"disparity", "8: Disparity on the segment", DisparityParams::specs(), runDisparity});
  s.push_back({"points", "9: Disparity to points", {}, [](StageContext& c, StereoFrame& f) {
                 f.cloud = PointCloud();
                 if (!f.input->calibration) return;
                 f.cloud = disparityToCloud(f.disparity[0], f.input->left, *f.input->calibration,
                                            f.seg[0].mask.empty() ? cv::Mat() : f.seg[0].mask);
                 c.report.count("points", static_cast<double>(f.cloud.countFinite()));
               }});
  return s;
}

// Statistics of a disparity map on its valid pixels.
nlohmann::json disparitySummary(const cv::Mat& d) {
  std::vector<float> v;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x)
      if (const float value = d.at<float>(y, x); std::isfinite(value)) v.push_back(value);
  if (v.empty()) return {{"valid", 0}, {"median", nullptr}};
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return {{"valid", v.size()}, {"median", v[v.size() / 2]}};
}

}  // namespace

const StereoPipeline& stereoPipeline() {
  static const StereoPipeline pipeline("stereo", stages());
  return pipeline;
}

nlohmann::json stereoResultsJson(const StereoFrame& f, const RunReport& report) {
  nlohmann::json images = nlohmann::json::array();
  for (int i = 0; i < 2; ++i) {
    const Segmentation& s = f.seg[i];
    nlohmann::json boxes = nlohmann::json::array();
    for (const Box& b : s.boxes) boxes.push_back({b.x0, b.row0, b.x1, b.row0 + b.rows});
    const cv::Rect bbox = s.mask.empty() ? cv::Rect() : cv::boundingRect(s.mask);
    images.push_back({{"image", i == 0 ? f.input->files.left : f.input->files.right},
                      {"trunk_pixels", s.mask.empty() ? 0 : cv::countNonZero(s.mask)},
                      {"trunk_box", {bbox.x, bbox.y, bbox.x + bbox.width, bbox.y + bbox.height}},
                      {"boxes", boxes},
                      {"border_row", s.borderRow},
                      {"disparity", f.disparity[i].empty() ? nlohmann::json(nullptr) : disparitySummary(f.disparity[i])}});
  }
  nlohmann::json r = {{"images", images},
                      {"matcher", f.matcher},
                      {"num_disparities", f.numDisparities},
                      {"rectified", f.input->rectified},
                      {"points", f.cloud.countFinite()}};
  addRunReportJson(report, r);
  return r;
}

}  // namespace orchard::stereo
