#include "stereo/stereo_eval.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "stereo/image_quality.h"
#include "stereo/stereo_pipeline.h"
#include "stereo/stereo_score_columns.h"

namespace orchard::stereo {

void StereoEvaluation::accumulate(const StereoEvaluation& other) {
  images.insert(images.end(), other.images.begin(), other.images.end());
  if (matcher.empty()) matcher = other.matcher;
}

double StereoEvaluation::mean(int side, double (*get)(const StereoImageScore&)) const {
  double sum = 0;
  int n = 0;
  for (const StereoImageScore& s : images) {
    if (side >= 0 && s.side != side) continue;
    const double v = get(s);
    if (!std::isfinite(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

int StereoEvaluation::count(int side, double (*get)(const StereoImageScore&)) const {
  int n = 0;
  for (const StereoImageScore& s : images)
    if ((side < 0 || s.side == side) && std::isfinite(get(s))) ++n;
  return n;
}

StereoEvaluation evaluateStereo(const StereoFrame& f, const StereoTruthImages& t, const StereoEvalOptions& o) {
  StereoEvaluation e;
  e.matcher = f.matcher;
  e.delta = o.delta;
  const cv::Mat* images[2] = {&f.input->left, &f.input->right};
  for (int side = 0; side < 2; ++side) {
    StereoImageScore s;
    s.frame = f.input->name;
    s.side = side;
    const cv::Mat& mask = f.seg[side].mask;
    if (!t.mask[side].empty() && !mask.empty()) {
      s.confusion = maskConfusion(mask, t.mask[side]);
      s.overlap = labelOverlap(mask, t.mask[side]);
    }
    if (!t.cutout[side].empty() && !mask.empty()) {
      const cv::Mat segmented = segmentedImage(*images[side], mask);
      s.ssim = ssim(segmented, t.cutout[side]);
      s.cwSsim = cwSsim(segmented, t.cutout[side]);
      s.ncc = ncc(segmented, t.cutout[side]);
      s.psnr = psnr(segmented, t.cutout[side]);
    }
    const cv::Mat& d = f.disparity[side];
    const cv::Mat& truth = t.disparity[side];
    if (!d.empty() && !truth.empty()) {
      if (t.denseDisparity) {
        const cv::Mat nonocc = side == 0 ? t.nonOccluded : cv::Mat();
        s.bad1All = middleburyBadPixels(d, truth, 1);
        s.bad2All = middleburyBadPixels(d, truth, 2);
        s.d1All = kittiD1(d, truth);
        if (!nonocc.empty()) {
          s.bad1Nonocc = middleburyBadPixels(d, truth, 1, nonocc);
          s.bad2Nonocc = middleburyBadPixels(d, truth, 2, nonocc);
          s.d1Nonocc = kittiD1(d, truth, nonocc);
        }
      } else {
        s.badAll = badPixelPercentAll(d, truth, o.delta);
        s.badTrunk = badPixelPercentOnTruth(d, truth, o.delta);
        s.medianError = medianDisparityError(d, truth);
      }
    }
    const bool scored = s.confusion || std::isfinite(s.ssim) || std::isfinite(s.badAll) || s.bad1All;
    if (scored) e.images.push_back(std::move(s));
  }
  return e;
}

namespace {

std::string cell(double v, bool percent) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(percent ? 2 : 4) << v;
  return s.str();
}

const char* sideName(int side) { return side == 0 ? "Left I_s^(1) (ref)" : side == 1 ? "Right I_s^(2) (tar)" : "Both"; }

}  // namespace

std::string stereoEvaluationMarkdown(const StereoEvaluation& e, const std::string& title) {
  std::ostringstream out;
  if (!title.empty()) out << "### " << title << "\n\n";
  out << "Matcher: " << e.matcher << "; means of per-image values per group (as the paper averages).\n\n";
  for (const ScoreTable& table : stereoScoreTables()) {
    std::vector<const ScoreColumn*> cols;
    for (const ScoreColumn& c : stereoScoreColumns())
      if (c.table == table.id && e.count(-1, c.get) > 0) cols.push_back(&c);
    if (cols.empty()) continue;
    out << "**" << table.title << "**";
    if (!table.note.empty()) out << " " << table.note;
    out << "\n\n| " << (table.id == "III" ? "Direction" : "Group") << " | images |";
    for (const ScoreColumn* c : cols) out << " " << c->label << " |";
    out << "\n|---|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) out << "---|";
    out << "\n";
    for (int side : {0, 1}) {
      const int n = e.count(side, cols.front()->get);
      if (n == 0) continue;
      out << "| " << (table.id == "III" ? (side == 0 ? "I_s^(1) -> I_s^(2)" : "I_s^(1) <- I_s^(2)") : sideName(side))
          << " | " << n << " |";
      for (const ScoreColumn* c : cols) out << " " << cell(e.mean(side, c->get), c->percentPoints) << " |";
      out << "\n";
    }
    out << "\n";
  }
  return out.str();
}

std::string stereoEvaluationCsv(const StereoEvaluation& e) {
  std::ostringstream out;
  out.precision(10);
  out << "frame,image";
  for (const ScoreColumn& c : stereoScoreColumns()) out << "," << c.key;
  out << "\n";
  for (const StereoImageScore& s : e.images) {
    out << "\"" << s.frame << "\"," << (s.side == 0 ? "left" : "right");
    for (const ScoreColumn& c : stereoScoreColumns()) {
      const double v = c.get(s);
      out << ",";
      if (std::isfinite(v)) out << v;
    }
    out << "\n";
  }
  for (int side : {0, 1}) {
    out << "mean," << (side == 0 ? "left" : "right");
    for (const ScoreColumn& c : stereoScoreColumns()) {
      const double v = e.mean(side, c.get);
      out << ",";
      if (std::isfinite(v)) out << v;
    }
    out << "\n";
  }
  return out.str();
}

nlohmann::json stereoEvaluationJson(const StereoEvaluation& e) {
  const auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json groups = nlohmann::json::object(), images = nlohmann::json::array();
  for (int side : {0, 1, -1}) {
    nlohmann::json g = {{"images", e.count(side, stereoScoreColumns().front().get)}};
    for (const ScoreColumn& c : stereoScoreColumns()) g[c.key] = value(e.mean(side, c.get));
    groups[side == 0 ? "left" : side == 1 ? "right" : "both"] = g;
  }
  for (const StereoImageScore& s : e.images) {
    nlohmann::json j = {{"frame", s.frame}, {"image", s.side == 0 ? "left" : "right"}};
    for (const ScoreColumn& c : stereoScoreColumns()) j[c.key] = value(c.get(s));
    images.push_back(j);
  }
  return {{"matcher", e.matcher}, {"delta", e.delta}, {"groups", groups}, {"images", images}};
}

}  // namespace orchard::stereo
