// The list of matchers, lookup by id, their parameters, and the two
// directions. Every matcher only implements the left reference; the right
// reference is obtained here, once for all, by flip-swap-flip.
//
// Not implemented: MRPG (Laureano & Paiva, the ISCC paper's ref. [18]). No
// public description is complete enough to reproduce it (pyramid levels,
// perceptual-grouping weights and window adaptation are not given), so a
// "MRPG" here would be an invention under the paper's name.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo {
namespace {

std::vector<MatcherInfo> build() {
  using namespace detail;
  // Table III's order, then the centroid baseline, then the OpenCV matchers.
  std::vector<MatcherInfo> all = {
      fixedWindowMatcher(),      shiftableWindowMatcher(), scanlineDpMatcher(),
      adaptiveWeightMatcher(),   adaptiveWeightNoSpatialMatcher(),
      guidedFilterMatcher(),     segmentSupportMatcher(),  centroidMatcher(),
      blockMatcher(),            sgbmMatcher(),            sgbm3WayMatcher(),
      censusBlockMatcher(),      censusSgbmMatcher(),
  };
  // A key outside its matcher's prefix would collide in presets sooner or
  // later: refuse it when the list is built, not when a user sets it.
  for (const MatcherInfo& m : all)
    for (const ParamSpec& s : m.params)
      if (s.key.rfind(keyPrefix(m.id), 0) != 0)
        throw Error("stereo matcher '" + m.id + "': parameter '" + s.key + "' lacks the prefix '" +
                    keyPrefix(m.id) + "'");
  return all;
}

std::string idList() {
  std::string out;
  for (const MatcherInfo& m : matchers()) out += (out.empty() ? "" : ", ") + m.id;
  return out;
}

// Matchers work on 8-bit BGR. Grey or BGRA inputs are converted rather than
// refused; anything else is an input error named by the matcher.
cv::Mat asBgr8(const cv::Mat& image, const std::string& what, const std::string& id) {
  if (image.empty()) throw Error("stereo matcher '" + id + "': the " + what + " image is empty");
  if (image.depth() != CV_8U)
    throw Error("stereo matcher '" + id + "': the " + what + " image is not 8-bit");
  if (image.channels() == 3) return image;
  cv::Mat out;
  if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  else throw Error("stereo matcher '" + id + "': the " + what + " image has " +
                   std::to_string(image.channels()) + " channels");
  return out;
}

void checkMask(const cv::Mat& mask, cv::Size size, const std::string& what, const std::string& id) {
  if (mask.empty()) return;
  if (mask.size() != size || mask.type() != CV_8U)
    throw Error("stereo matcher '" + id + "': the " + what + " mask must be 8-bit, one channel, " +
                std::to_string(size.width) + "x" + std::to_string(size.height));
}

MatchInput flipped(const MatchInput& in) {
  MatchInput f = in;
  const auto flip = [](const cv::Mat& m) {
    cv::Mat out;
    if (!m.empty()) cv::flip(m, out, 1);
    return out;
  };
  // The right image becomes a left one once mirrored: swap roles as well.
  f.reference = flip(in.reference);
  f.target = flip(in.target);
  f.referenceMask = flip(in.referenceMask);
  f.targetMask = flip(in.targetMask);
  return f;
}

}  // namespace

const std::vector<MatcherInfo>& matchers() {
  static const std::vector<MatcherInfo> all = build();
  return all;
}

const MatcherInfo& matcherById(const std::string& id) {
  for (const MatcherInfo& m : matchers())
    if (m.id == id) return m;
  throw ParamError("unknown stereo matcher \"" + id + "\" (expected one of " + idList() + ")");
}

std::vector<std::string> matcherIds() {
  std::vector<std::string> ids;
  for (const MatcherInfo& m : matchers()) ids.push_back(m.id);
  return ids;
}

ParamSpecList allMatcherParamSpecs() {
  ParamSpecList all;
  for (const MatcherInfo& m : matchers()) all.insert(all.end(), m.params.begin(), m.params.end());
  return all;
}

ParamSet defaultMatcherParams() { return ParamSet(allMatcherParamSpecs()); }

cv::Mat matchLeft(const MatcherInfo& m, const MatchInput& input, const ParamSet& params) {
  MatchInput in = input;
  in.reference = asBgr8(input.reference, "reference", m.id);
  in.target = asBgr8(input.target, "target", m.id);
  if (in.reference.size() != in.target.size())
    throw Error("stereo matcher '" + m.id + "': reference and target differ in size");
  checkMask(in.referenceMask, in.reference.size(), "reference", m.id);
  checkMask(in.targetMask, in.reference.size(), "target", m.id);
  if (in.numDisparities < 1)
    throw Error("stereo matcher '" + m.id + "': numDisparities must be at least 1");
  if (in.minDisparity < 0)
    throw Error("stereo matcher '" + m.id + "': minDisparity must be >= 0 (disparities are x_ref - x_target)");
  cv::Mat d = m.leftReference(in, params);
  CV_Assert(d.type() == CV_32F && d.size() == in.reference.size());
  // Whatever a matcher did, nothing survives outside the mask.
  detail::clearOutside(d, in.referenceMask);
  return d;
}

cv::Mat matchRight(const MatcherInfo& m, const MatchInput& input, const ParamSet& params) {
  // Mirrored, the right image is a left reference whose target is the
  // mirrored left image: left x = right x + d becomes x' - d. The matcher's
  // positive disparities are therefore the right image's, mirrored back.
  cv::Mat d = matchLeft(m, flipped(input), params);
  cv::flip(d, d, 1);
  return d;
}

int numDisparitiesFor(double maxDisparity) {
  const double m = std::isfinite(maxDisparity) && maxDisparity > 0 ? maxDisparity : 0;
  return 16 * static_cast<int>(std::ceil((m + 16) / 16));
}

}  // namespace orchard::stereo
