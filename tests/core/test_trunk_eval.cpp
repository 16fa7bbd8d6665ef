// Ground-truth files and Table II style scoring of trunk detections.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/trunk_eval.h"
#include "eval/trunk_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

// Each test gets its own directory so parallel ctest runs never share files.
class TrunkTruthFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "orchard-truth-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static void write(const std::string& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }
  // Names of everything in the directory except `keep`: catches leftover temps.
  std::vector<std::string> othersThan(const std::string& keep) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != keep) names.push_back(e.path().filename().string());
    return names;
  }
  // Loading must fail with an IoError naming the file and the problem, and
  // must never rewrite or "repair" the corrupt file.
  void expectLoadFails(const std::string& text, const std::string& problem) {
    const std::string p = path("bad.json");
    write(p, text);
    try {
      loadTrunkTruth(p);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(p), std::string::npos) << m;
      EXPECT_NE(m.find(problem), std::string::npos) << "expected '" << problem << "' in: " << m;
      EXPECT_EQ(e.path(), p);
    }
    EXPECT_EQ(readFile(p), text);
  }
  fs::path dir_;
};

TrunkGroundTruth sampleTruth() {
  TrunkGroundTruth t;
  t.source = "synth orchard seed=42";
  t.trunks = {{1.25, -0.5, 0.12, true}, {7.0 / 3.0, 0.1, 0.2, false}, {-4.0, 1e-3, 0.0, true}};
  return t;
}

const std::string kValid =
    R"({"schema_version": 1, "frame": "ground", "source": "hand",
        "trunks": [{"x": 1, "y": 2, "diameter": 0.1}, {"x": 3, "y": 4, "diameter": 0.2}]})";

TrunkGroundTruth truths(std::initializer_list<TrunkTruth> list) {
  TrunkGroundTruth t;
  t.trunks = list;
  return t;
}

}  // namespace

TEST_F(TrunkTruthFiles, RoundTripKeepsEveryFieldIncludingInvisible) {
  const TrunkGroundTruth in = sampleTruth();
  saveTrunkTruth(in, path("t.json"));
  const TrunkGroundTruth out = loadTrunkTruth(path("t.json"));
  EXPECT_EQ(out.source, in.source);
  ASSERT_EQ(out.trunks.size(), in.trunks.size());
  for (std::size_t i = 0; i < in.trunks.size(); ++i) {
    SCOPED_TRACE(i);
    // Exact equality: doubles must survive the text format bit for bit.
    EXPECT_EQ(out.trunks[i].x, in.trunks[i].x);
    EXPECT_EQ(out.trunks[i].y, in.trunks[i].y);
    EXPECT_EQ(out.trunks[i].diameter, in.trunks[i].diameter);
    EXPECT_EQ(out.trunks[i].visible, in.trunks[i].visible);
  }
  const auto j = nlohmann::json::parse(readFile(path("t.json")));
  EXPECT_EQ(j.at("schema_version"), kTrunkTruthSchemaVersion);
  EXPECT_EQ(j.at("frame"), "ground");
}

TEST_F(TrunkTruthFiles, VisibleAndFrameAreOptionalOnLoad) {
  write(path("t.json"), kValid);
  const TrunkGroundTruth t = loadTrunkTruth(path("t.json"));
  ASSERT_EQ(t.trunks.size(), 2u);
  EXPECT_TRUE(t.trunks[0].visible);
  EXPECT_TRUE(t.trunks[1].visible);
  EXPECT_DOUBLE_EQ(t.trunks[1].y, 4.0);
  EXPECT_EQ(t.source, "hand");
  write(path("u.json"), R"({"schema_version":1,"trunks":[]})");
  EXPECT_TRUE(loadTrunkTruth(path("u.json")).trunks.empty());
}

TEST_F(TrunkTruthFiles, CorruptFilesThrowIoErrorNamingFileAndProblem) {
  expectLoadFails("{\"schema_version\": 1, \"trunks\": [", "invalid JSON");
  expectLoadFails(kValid.substr(0, kValid.size() / 2), "invalid JSON");  // truncated
  expectLoadFails("not json at all", "invalid JSON");
  expectLoadFails("", "invalid JSON");
  expectLoadFails(R"({"schema_version":1,"frame":"ground"})", "missing \"trunks\"");
  expectLoadFails(R"({"schema_version":1,"trunks":{}})", "trunks: expected an array");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":1,"y":2,"diameter":0.1},
                    {"x":1,"y":2,"diameter":"0.2"}]})",
                  "trunks[1].diameter: expected a number");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":1,"diameter":0.1}]})", "trunks[0].y: missing");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":true,"y":2,"diameter":0.1}]})",
                  "trunks[0].x: expected a number");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":1,"y":2,"diameter":-0.1}]})",
                  "trunks[0].diameter: negative");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":1e999,"y":2,"diameter":0.1}]})", "1e999");
  expectLoadFails(R"({"schema_version":1,"trunks":[{"x":1,"y":2,"diameter":0.1,"visible":"no"}]})",
                  "trunks[0].visible: expected true or false");
  expectLoadFails(R"({"schema_version":1,"trunks":[3]})", "trunks[0]: expected an object");
  expectLoadFails(R"({"schema_version":3,"trunks":[]})",
                  "written by a newer OrchardLab (schema 3; this version reads 1)");
  expectLoadFails(R"({"trunks":[]})", "missing schema_version");
  expectLoadFails(R"({"schema_version":"1","trunks":[]})", "schema_version: expected an integer");
  expectLoadFails(R"({"schema_version":1,"frame":"sensor","trunks":[]})",
                  "frame: expected \"ground\", got \"sensor\"");
  expectLoadFails("[1, 2]", "expected a JSON object");
}

TEST_F(TrunkTruthFiles, MissingFileThrowsIoErrorNamingIt) {
  const std::string p = path("absent.json");
  try {
    loadTrunkTruth(p);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), p);
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
  }
}

TEST_F(TrunkTruthFiles, SuccessfulSaveLeavesNoTemporaryFiles) {
  saveTrunkTruth(sampleTruth(), path("t.json"));
  saveTrunkTruth(sampleTruth(), path("t.json"));  // replace an existing file too
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TrunkTruthFiles, FailingSaveThrowsAndLeavesOtherFilesAlone) {
  saveTrunkTruth(sampleTruth(), path("keep.json"));
  const std::string before = readFile(path("keep.json"));
  const std::string target = path("no-such-dir/t.json");
  try {
    saveTrunkTruth(TrunkGroundTruth{}, target);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
  EXPECT_EQ(readFile(path("keep.json")), before);
  EXPECT_TRUE(othersThan("keep.json").empty());
}

// The rename is the last step of an atomic save; when it fails (here the target
// is a non-empty directory, which works even as root) the temporary file must
// be gone and the target untouched.
TEST_F(TrunkTruthFiles, FailedReplaceLeavesTargetAndNoTemporary) {
  fs::create_directory(path("t.json"));
  write(path("t.json/inside"), "x");
  EXPECT_THROW(saveTrunkTruth(sampleTruth(), path("t.json")), IoError);
  EXPECT_TRUE(fs::is_directory(path("t.json")));
  EXPECT_EQ(readFile(path("t.json/inside")), "x");
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TrunkTruthFiles, SaveIntoReadOnlyDirectoryKeepsPreviousFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  saveTrunkTruth(sampleTruth(), path("t.json"));
  const std::string before = readFile(path("t.json"));
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(saveTrunkTruth(TrunkGroundTruth{}, path("t.json")), IoError);
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_EQ(readFile(path("t.json")), before);
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TrunkTruthFiles, SaveRefusesValuesThatCouldNotLoadBack) {
  saveTrunkTruth(sampleTruth(), path("t.json"));
  const std::string before = readFile(path("t.json"));
  TrunkGroundTruth bad = sampleTruth();
  bad.trunks[1].x = std::nan("");
  EXPECT_THROW(saveTrunkTruth(bad, path("t.json")), IoError);
  bad = sampleTruth();
  bad.trunks[0].diameter = -1;
  EXPECT_THROW(saveTrunkTruth(bad, path("t.json")), IoError);
  EXPECT_EQ(readFile(path("t.json")), before);
}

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
      "0-5 m,2,2,2,2,1,1,,\n"
      "5-10 m,1,0,0,0,,0,,\n"
      "10+ m,0,0,0,0,,,,\n"
      "Total,3,2,2,2,1,0.666667,0.1,0.141421\n";
  EXPECT_EQ(evaluationCsv(e), expected);
}
