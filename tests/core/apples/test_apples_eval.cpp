// Apple evaluation: the paper's TPR / FPR, one-to-one matching by centre or by
// box, error statistics per visibility group, accumulation and exports.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apples/apple_eval.h"
#include "framework/errors.h"

using namespace orchard;
using namespace orchard::apples;

namespace {

AppleTruth truthAt(double x, double d, AppleVisibility v) {
  AppleTruth t;
  t.centre = {x, 0, 1};
  t.diameter = d;
  t.visibility = v;
  return t;
}

DetectedApple det(double x, double d, double u = NAN, double v = NAN) {
  DetectedApple a;
  a.centre = {x, 0, 1};
  a.diameter = d;
  a.u = u;
  a.v = v;
  return a;
}

}  // namespace

TEST(AppleEval, TprFprAndErrorsAsThePaperDefines) {
  const AppleTruthList truth{truthAt(0.0, 0.070, AppleVisibility::Full), truthAt(0.2, 0.080, AppleVisibility::Full),
                             truthAt(0.4, 0.060, AppleVisibility::Partial), truthAt(0.6, 0.075, AppleVisibility::Partial)};
  // Two good detections, one duplicate of truth 0 (one-to-one: a false positive),
  // one far from everything.
  const std::vector<DetectedApple> d{det(0.004, 0.066), det(0.205, 0.090), det(0.010, 0.070), det(1.5, 0.07)};
  const AppleEvaluation e = evaluateApples(d, truth);
  EXPECT_EQ(e.all().truths, 4);
  EXPECT_EQ(e.all().truePositives, 2);
  EXPECT_DOUBLE_EQ(e.all().tpr(), 0.5);
  EXPECT_EQ(e.falsePositives, 2);
  EXPECT_DOUBLE_EQ(e.fpr(), 0.5);  // wrong clusters over the apples in the scene
  EXPECT_EQ(e.groups[0].truePositives, 2);  // both fully visible
  EXPECT_EQ(e.groups[1].truePositives, 0);
  EXPECT_EQ(e.missed, (std::vector<int>{2, 3}));
  // The nearer duplicate wins truth 0: Δx = +4 mm, Δd = -4 mm; truth 1: +5 mm, +10 mm.
  ASSERT_EQ(e.all().dx.size(), 2u);
  EXPECT_NEAR(mean(e.all().dx), 0.0045, 1e-12);
  EXPECT_NEAR(correctedStd(e.all().dx), std::sqrt(2 * 0.0005 * 0.0005 / 1), 1e-12);  // n-1
  EXPECT_NEAR(mean(e.all().dd), 0.003, 1e-12);
  EXPECT_TRUE(std::isnan(e.groups[1].tpr() * 0 + mean(e.groups[1].dd)));
}

TEST(AppleEval, BoxMatchingForEstimatedCentresAndIgnoredBalls) {
  AppleTruth a = truthAt(0.0, 0.07, AppleVisibility::Full);
  a.centreKnown = false;
  a.box = ImageBox{100, 100, 150, 150};
  AppleTruth ball = truthAt(0.3, 0.12, AppleVisibility::Full);
  ball.kind = "ball";
  ball.centreKnown = false;
  ball.box = ImageBox{300, 300, 400, 400};
  // Detection 0 lies in the apple's box though its centre is 10 cm off the
  // (estimated) centre: the box decides. Detection 1 is the ball: neither TP
  // nor FP. Detection 2 falls in no box.
  const std::vector<DetectedApple> d{det(0.1, 0.075, 120, 130), det(0.3, 0.1, 350, 350), det(0.0, 0.07, 10, 10)};
  AppleEvalOptions o;
  const AppleEvaluation e = evaluateApples(d, {a, ball}, o);
  EXPECT_EQ(e.all().truths, 1);  // the ball is not counted
  EXPECT_EQ(e.all().truePositives, 1);
  EXPECT_TRUE(e.all().dx.empty());  // no Δx against an estimated centre
  ASSERT_EQ(e.all().dd.size(), 1u);
  EXPECT_NEAR(e.all().dd[0], 0.005, 1e-12);
  EXPECT_EQ(e.ignored, 1);
  EXPECT_EQ(e.falsePositives, 1);
  // Partial labels: the unmatched detection is "unlabelled", FPR undefined.
  o.exhaustiveTruth = false;
  const AppleEvaluation p = evaluateApples(d, {a, ball}, o);
  EXPECT_EQ(p.falsePositives, 0);
  EXPECT_EQ(p.unlabelled, 1);
  EXPECT_TRUE(std::isnan(p.fpr()));
  // A detection without a pixel cannot match a box.
  const AppleEvaluation q = evaluateApples({det(0.0, 0.07)}, {a});
  EXPECT_EQ(q.all().truePositives, 0);
}

TEST(AppleEval, AccumulatesFramesAndRejectsBadInput) {
  const AppleTruthList t{truthAt(0, 0.07, AppleVisibility::Full)};
  AppleEvaluation total;
  total.accumulate(evaluateApples({det(0.001, 0.071)}, t));
  total.accumulate(evaluateApples({}, t));
  total.accumulate(total);  // into itself: doubles, never reads while appending
  EXPECT_EQ(total.frames, 4);
  EXPECT_EQ(total.all().truths, 4);
  EXPECT_EQ(total.all().truePositives, 2);
  EXPECT_EQ(total.all().dd.size(), 2u);
  EXPECT_THROW(evaluateApples({det(NAN, 0.07)}, t), Error);
  AppleEvalOptions bad;
  bad.matchRadius = -1;
  EXPECT_THROW(evaluateApples({}, t, bad), Error);
}

TEST(AppleEval, ExportsCarryTheFigures) {
  const AppleTruthList t{truthAt(0, 0.07, AppleVisibility::Full), truthAt(0.2, 0.07, AppleVisibility::Partial)};
  const AppleEvaluation e = evaluateApples({det(0.002, 0.075)}, t);
  const std::string md = appleEvaluationMarkdown(e, "Apples");
  EXPECT_NE(md.find("### Apples"), std::string::npos);
  EXPECT_NE(md.find("| All | 2 | 1 (50.0%) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2.0 |"), std::string::npos) << md;  // Δx = 2 mm
  const std::string csv = appleEvaluationCsv(e);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 4 groups
  EXPECT_NE(csv.find("All,2,1,0.5,2,"), std::string::npos) << csv;
  const auto j = nlohmann::json::parse(appleEvaluationJson(e));
  EXPECT_EQ(j["groups"][3]["name"], "All");
  EXPECT_DOUBLE_EQ(j["groups"][3]["tpr"].get<double>(), 0.5);
  EXPECT_NEAR(j["groups"][3]["diameter_error_m"]["mean"].get<double>(), 0.005, 1e-12);
  EXPECT_TRUE(j["groups"][3]["dx_m"]["std"].is_null());  // one value: undefined
  EXPECT_EQ(j["missed"], nlohmann::json::array({1}));
}
