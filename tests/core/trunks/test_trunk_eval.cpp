// Table II style scoring of trunk detections.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "trunks/trunk_eval.h"
#include "annotation/frame_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

FrameTruth truths(std::initializer_list<TrunkTruth> list) {
  FrameTruth t;
  t.trunks = list;
  return t;
}

}  // namespace

TEST(TrunkEval, PerfectDetectionsScoreFullMarks) {
  const auto gt = truths({{2, 0}, {7, 1}, {12, -1}});
  const auto e = evaluateTrunks({{2, 0}, {7, 1}, {12, -1}}, gt);
  ASSERT_EQ(e.bands.size(), 4u);
  EXPECT_EQ(e.bands[0].name, "0-5 m");
  EXPECT_EQ(e.bands[1].name, "5-10 m");
  EXPECT_EQ(e.bands[2].name, "10+ m");
  EXPECT_EQ(e.bands[3].name, "Total");
  for (const BandCounts& b : e.bands) {
    SCOPED_TRACE(b.name);
    EXPECT_DOUBLE_EQ(b.precision(), 1.0);
    EXPECT_DOUBLE_EQ(b.recall(), 1.0);
  }
  EXPECT_EQ(e.bands[3].truths, 3);
  EXPECT_EQ(e.matches.size(), 3u);
  EXPECT_TRUE(e.falsePositives.empty());
  EXPECT_TRUE(e.missed.empty());
  EXPECT_EQ(e.frames, 1);
}

TEST(TrunkEval, OneFalsePositive) {
  const auto e = evaluateTrunks({{2, 0}, {3, 3}}, truths({{2, 0}}));
  EXPECT_EQ(e.bands[3].detections, 2);
  EXPECT_EQ(e.bands[3].truePositives, 1);
  EXPECT_DOUBLE_EQ(e.bands[3].precision(), 0.5);
  EXPECT_DOUBLE_EQ(e.bands[3].recall(), 1.0);
  EXPECT_EQ(e.falsePositives, std::vector<int>{1});
}

TEST(TrunkEval, OneMiss) {
  const auto e = evaluateTrunks({{2, 0}}, truths({{2, 0}, {6, 0}}));
  EXPECT_DOUBLE_EQ(e.bands[3].precision(), 1.0);
  EXPECT_DOUBLE_EQ(e.bands[3].recall(), 0.5);
  EXPECT_EQ(e.missed, std::vector<int>{1});
  EXPECT_EQ(e.bands[1].truths, 1);
  EXPECT_EQ(e.bands[1].matchedTruths, 0);
}

TEST(TrunkEval, TwoDetectionsNearOneTruthGiveOneTpOneFp) {
  const auto e = evaluateTrunks({{2.3, 0}, {2.1, 0}}, truths({{2, 0}}));
  EXPECT_EQ(e.bands[3].truePositives, 1);
  EXPECT_EQ(e.bands[3].matchedTruths, 1);
  ASSERT_EQ(e.matches.size(), 1u);
  EXPECT_EQ(e.matches[0].detection, 1);  // the nearer one keeps the truth
  EXPECT_EQ(e.falsePositives, std::vector<int>{0});
}

TEST(TrunkEval, DetectionBetweenTwoTruthsGoesToTheNearer) {
  const auto e = evaluateTrunks({{3.45, 0}}, truths({{3, 0}, {4, 0}}), {0.7, {5, 10}});
  ASSERT_EQ(e.matches.size(), 1u);
  EXPECT_EQ(e.matches[0].truth, 0);
  EXPECT_EQ(e.missed, std::vector<int>{1});
}

// Matching detection by detection (index order) would give detection 0 the
// nearer truth 1 and leave detection 1 unmatched; nearest-pair-first matches both.
TEST(TrunkEval, GreedyTakesNearestPairsFirstNotDetectionOrder) {
  const auto e = evaluateTrunks({{3.6, 0}, {3.95, 0}}, truths({{3, 0}, {4, 0}}), {0.7, {5, 10}});
  EXPECT_EQ(e.bands[3].truePositives, 2);
  EXPECT_TRUE(e.falsePositives.empty());
  EXPECT_TRUE(e.missed.empty());
}

TEST(TrunkEval, EqualDistancesBreakTiesByIndex) {
  const auto e = evaluateTrunks({{3.5, 0}}, truths({{4, 0}, {3, 0}}), {0.5, {5, 10}});
  ASSERT_EQ(e.matches.size(), 1u);
  EXPECT_EQ(e.matches[0].truth, 0);
}

TEST(TrunkEval, MatchRadiusIsInclusive) {
  const auto at = evaluateTrunks({{2.5, 0}}, truths({{2, 0}}), {0.5, {5, 10}});
  EXPECT_EQ(at.bands[3].truePositives, 1);
  const auto beyond = evaluateTrunks({{2.5000001, 0}}, truths({{2, 0}}), {0.5, {5, 10}});
  EXPECT_EQ(beyond.bands[3].truePositives, 0);
  EXPECT_EQ(beyond.falsePositives, std::vector<int>{0});
  EXPECT_EQ(beyond.missed, std::vector<int>{0});
}

TEST(TrunkEval, DetectionAndTruthAreBandedByTheirOwnRange) {
  const auto e = evaluateTrunks({{5.1, 0}}, truths({{4.9, 0}}));
  EXPECT_EQ(e.bands[0].truths, 1);
  EXPECT_EQ(e.bands[0].matchedTruths, 1);
  EXPECT_EQ(e.bands[0].detections, 0);
  EXPECT_TRUE(std::isnan(e.bands[0].precision()));
  EXPECT_DOUBLE_EQ(e.bands[0].recall(), 1.0);
  EXPECT_EQ(e.bands[1].detections, 1);
  EXPECT_EQ(e.bands[1].truePositives, 1);
  EXPECT_EQ(e.bands[1].truths, 0);
  EXPECT_DOUBLE_EQ(e.bands[1].precision(), 1.0);
  EXPECT_TRUE(std::isnan(e.bands[1].recall()));
}

TEST(TrunkEval, RangeIsPlanarDistanceAndEdgesBelongToTheFartherBand) {
  // (3, 4) is at exactly 5 m; (0, -10) at exactly 10 m.
  const auto e = evaluateTrunks({}, truths({{3, 4}, {0, -10}, {0, 4.99}}));
  EXPECT_EQ(e.bands[0].truths, 1);
  EXPECT_EQ(e.bands[1].truths, 1);
  EXPECT_EQ(e.bands[2].truths, 1);
}

TEST(TrunkEval, InvisibleTruthsAreDontCare) {
  auto gt = truths({{2, 0}, {6, 0}, {8, 0}});
  gt.trunks[1].visible = false;  // detected below: no FP
  gt.trunks[2].visible = false;  // not detected: no miss
  const auto e = evaluateTrunks({{2, 0}, {6.1, 0}}, gt);
  EXPECT_EQ(e.bands[3].truths, 1);
  EXPECT_EQ(e.bands[3].detections, 1);
  EXPECT_EQ(e.bands[1].detections, 0);
  EXPECT_EQ(e.bands[1].truths, 0);
  EXPECT_TRUE(e.falsePositives.empty());
  EXPECT_TRUE(e.missed.empty());
  ASSERT_EQ(e.ignoredMatches.size(), 1u);
  EXPECT_EQ(e.ignoredMatches[0].detection, 1);
  EXPECT_EQ(e.ignoredMatches[0].truth, 1);
  EXPECT_EQ(e.errors.size(), 1u);  // the ignored match is no position error
}

TEST(TrunkEval, ErrorMeanAndCorrectedStd) {
  const auto gt = truths({{2, 0}, {2, 3}, {2, -3}});
  const auto e = evaluateTrunks({{2.1, 0}, {2, 3.2}, {2.3, -3}}, gt);
  ASSERT_EQ(e.errors.size(), 3u);
  EXPECT_NEAR(e.errorMean(), 0.2, 1e-12);
  EXPECT_NEAR(e.errorStd(), 0.1, 1e-12);  // n-1: sqrt((0.01+0+0.01)/2)
  const auto one = evaluateTrunks({{2.1, 0}}, truths({{2, 0}}));
  EXPECT_NEAR(one.errorMean(), 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(one.errorStd()));
  EXPECT_TRUE(std::isnan(TrunkEvaluation{}.errorMean()));
}

TEST(TrunkEval, AccumulateSumsCountsAndErrorsOverFrames) {
  TrunkEvaluation all;
  all.accumulate(evaluateTrunks({{2.1, 0}, {3, 3}}, truths({{2, 0}})));
  all.accumulate(evaluateTrunks({{6.2, 0}}, truths({{6, 0}, {12, 0}})));
  EXPECT_EQ(all.frames, 2);
  ASSERT_EQ(all.bands.size(), 4u);
  EXPECT_EQ(all.bands[0].truths, 1);
  EXPECT_EQ(all.bands[0].detections, 2);
  EXPECT_EQ(all.bands[1].truePositives, 1);
  EXPECT_EQ(all.bands[2].truths, 1);
  EXPECT_EQ(all.bands[3].truths, 3);
  EXPECT_EQ(all.bands[3].matchedTruths, 2);
  EXPECT_EQ(all.bands[3].detections, 3);
  EXPECT_EQ(all.bands[3].truePositives, 2);
  ASSERT_EQ(all.errors.size(), 2u);
  EXPECT_NEAR(all.errorMean(), 0.15, 1e-12);
  std::size_t bandErrors = 0;
  for (std::size_t b = 0; b + 1 < all.bands.size(); ++b) bandErrors += all.bands[b].errors.size();
  EXPECT_EQ(bandErrors, all.errors.size());  // every error in exactly one band...
  EXPECT_EQ(all.bands.back().errors.size(), all.errors.size());  // ...and in the total
  EXPECT_TRUE(all.falsePositives.empty());  // per-frame indices are dropped
  EXPECT_TRUE(all.missed.empty());

  TrunkEvaluation other = evaluateTrunks({}, truths({}), {0.5, {5}});
  EXPECT_THROW(all.accumulate(other), Error);
  EXPECT_EQ(all.bands[3].truths, 3);  // unchanged by the refused accumulate
}

TEST(TrunkEval, RejectsInvalidOptionsAndPositions) {
  EXPECT_THROW(evaluateTrunks({}, truths({}), {-1, {5}}), Error);
  EXPECT_THROW(evaluateTrunks({}, truths({}), {0.5, {10, 5}}), Error);
  EXPECT_THROW(evaluateTrunks({}, truths({}), {0.5, {0, 5}}), Error);
  EXPECT_THROW(evaluateTrunks({{std::nan(""), 0}}, truths({})), Error);
}

TEST(TrunkEval, MarkdownFollowsTableTwoLayout) {
  // 0-5 m: 3 truths, 2 found, 2 detections; 5-10 m: 1 truth found, 1 FP;
  // 10+ m: nothing at all.
  const auto gt = truths({{1, 0}, {2, 0}, {3, 0}, {6, 0}});
  const auto e = evaluateTrunks({{1.1, 0}, {2, 0.1}, {6, 0}, {8, 0}}, gt);
  const std::string md = evaluationMarkdown(e, "Data #1");
  EXPECT_NE(md.find("### Data #1"), std::string::npos) << md;
  EXPECT_NE(md.find("| | 0-5 m | 5-10 m | 10+ m | Total |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| Number of tree | 3 | 1 | 0 | 4 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| Precision | 100.0% | 50.0% | N/A | 75.0% |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| Recall | 66.7% | 100.0% | N/A | 75.0% |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("Position error: 0.067 \u00b1 0.058 m"), std::string::npos) << md;
  EXPECT_NE(md.find("3 matches"), std::string::npos) << md;
  // Per band: the 0-5 m true positives are 0.1 m off, the 5-10 m one exactly on.
  EXPECT_NE(md.find("| Position error (m) | 0.100 \u00b1 0.000 | 0.000 | N/A | 0.067 \u00b1 0.058 |"), std::string::npos)
      << md;
  EXPECT_DOUBLE_EQ(e.bands[0].errorMean(), 0.1);
  EXPECT_EQ(e.bands[1].errors.size(), 1u);
  EXPECT_TRUE(std::isnan(e.bands[1].errorStd()));
}

TEST(TrunkEval, UndefinedRatesAreNaInMarkdownAndNullInJson) {
  const auto e = evaluateTrunks({}, truths({}));
  const std::string md = evaluationMarkdown(e, "");
  EXPECT_EQ(md.find("###"), std::string::npos);
  EXPECT_NE(md.find("| Precision | N/A | N/A | N/A | N/A |"), std::string::npos) << md;
  EXPECT_NE(md.find("Position error: N/A"), std::string::npos) << md;
  const auto j = nlohmann::json::parse(evaluationJson(e));
  ASSERT_EQ(j.at("bands").size(), 4u);
  for (const auto& b : j.at("bands")) {
    EXPECT_TRUE(b.at("precision").is_null()) << b;
    EXPECT_TRUE(b.at("recall").is_null()) << b;
  }
  EXPECT_TRUE(j.at("position_error_m").at("mean").is_null());
  EXPECT_TRUE(j.at("position_error_m").at("std").is_null());
  EXPECT_EQ(j.at("position_error_m").at("count"), 0);
}

TEST(TrunkEval, JsonCarriesCountsRatesAndIndices) {
  const auto e = evaluateTrunks({{2, 0}, {3, 3}, {6.1, 0}}, truths({{2, 0}, {6, 0}, {11, 0}}));
  const auto j = nlohmann::json::parse(evaluationJson(e));
  EXPECT_EQ(j.at("frames"), 1);
  const auto& total = j.at("bands").at(3);
  EXPECT_EQ(total.at("name"), "Total");
  EXPECT_EQ(total.at("truths"), 3);
  EXPECT_EQ(total.at("matched_truths"), 2);
  EXPECT_EQ(total.at("detections"), 3);
  EXPECT_EQ(total.at("true_positives"), 2);
  EXPECT_NEAR(total.at("precision").get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(j.at("false_positives"), nlohmann::json::array({1}));
  EXPECT_EQ(j.at("missed"), nlohmann::json::array({2}));
  EXPECT_EQ(j.at("position_error_m").at("count"), 2);
  EXPECT_NEAR(j.at("position_error_m").at("mean").get<double>(), 0.05, 1e-12);
}

TEST(TrunkEval, CsvIsOneCleanRowPerBand) {
  const auto e = evaluateTrunks({{2, 0}, {2.2, 3}}, truths({{2, 0}, {2, 3}, {6, 0}}));
  const std::string expected =
      "band,truths,matched_truths,detections,true_positives,precision,recall,error_mean_m,"
      "error_std_m\n"
      "0-5 m,2,2,2,2,1,1,0.1,0.141421\n"
      "5-10 m,1,0,0,0,,0,,\n"
      "10+ m,0,0,0,0,,,,\n"
      "Total,3,2,2,2,1,0.666667,0.1,0.141421\n";
  EXPECT_EQ(evaluationCsv(e), expected);
}
