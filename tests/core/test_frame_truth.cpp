// Ground-truth sidecars, dataset files and session files: exact round trips,
// clear refusals that leave the file untouched, and atomic saves.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "annotation/dataset.h"
#include "annotation/frame_truth.h"
#include "annotation/session.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/json_fields.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

// Each test gets its own directory so parallel ctest runs never share files.
class TruthFiles : public ::testing::Test {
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
      loadFrameTruth(p);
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

FrameTruth sampleTruth() {
  FrameTruth t;
  t.source = "synth orchard seed=42";
  t.trunks = {{1.25, -0.5, 0.12, true}, {7.0 / 3.0, 0.1, 0.2, false}, {-4.0, 1e-3, 0.0, true}};
  return t;
}

// Every field of every object type, with values that do not print exactly.
FrameTruth fullTruth() {
  FrameTruth t = sampleTruth();
  t.frame = "scene_000.pcd";
  AppleTruth a;
  a.id = "2118";
  a.kind = "bicoloured";
  a.centre = {0.1 / 3.0, -0.2, 1.4};
  a.centreKnown = false;
  a.diameter = 0.0725;
  a.visibility = AppleVisibility::Partial;
  a.box = ImageBox{10.5, 20, 60.25, 80};
  AppleTruth b;
  b.centre = {0, 0, 1};
  b.diameter = 0.08;
  b.visibility = AppleVisibility::Full;
  t.apples = {a, b};
  t.rejected = {{"trunk", {3.0, 1.0 / 7.0, 0}}, {"apple", {0.1, 0.2, 1.3}}};
  t.exhaustive = false;  // only some fruit labelled, as in the GRAP frames
  return t;
}

const std::string kValid =
    R"({"schema_version": 1, "frame": "ground", "source": "hand",
        "trunks": [{"x": 1, "y": 2, "diameter": 0.1}, {"x": 3, "y": 4, "diameter": 0.2}]})";

}  // namespace

TEST_F(TruthFiles, RoundTripKeepsEveryFieldIncludingInvisible) {
  const FrameTruth in = sampleTruth();
  saveFrameTruth(in, path("t.json"));
  const FrameTruth out = loadFrameTruth(path("t.json"));
  EXPECT_EQ(out.source, in.source);
  ASSERT_EQ(out.trunks.size(), in.trunks.size());
  for (std::size_t i = 0; i < in.trunks.size(); ++i) {
    SCOPED_TRACE(i);
    // Positions to the millimetre, diameters to 0.1 mm; within that, exact.
    EXPECT_EQ(out.trunks[i].x, roundedForJson(in.trunks[i].x, 3));
    EXPECT_EQ(out.trunks[i].y, roundedForJson(in.trunks[i].y, 3));
    EXPECT_EQ(out.trunks[i].diameter, roundedForJson(in.trunks[i].diameter, 4));
    EXPECT_NEAR(out.trunks[i].x, in.trunks[i].x, 0.0005);
    EXPECT_EQ(out.trunks[i].visible, in.trunks[i].visible);
  }
  const auto j = nlohmann::json::parse(readFile(path("t.json")));
  EXPECT_EQ(j.at("schema_version"), kFrameTruthSchemaVersion);
  EXPECT_EQ(j.at("kind"), "orchardlab-frame-truth");
}

TEST_F(TruthFiles, VisibleAndFrameAreOptionalOnLoad) {
  write(path("t.json"), kValid);
  const FrameTruth t = loadFrameTruth(path("t.json"));
  ASSERT_EQ(t.trunks.size(), 2u);
  EXPECT_TRUE(t.trunks[0].visible);
  EXPECT_TRUE(t.trunks[1].visible);
  EXPECT_DOUBLE_EQ(t.trunks[1].y, 4.0);
  EXPECT_EQ(t.source, "hand");
  write(path("u.json"), R"({"schema_version":1,"trunks":[]})");
  EXPECT_TRUE(loadFrameTruth(path("u.json")).trunks.empty());
}

TEST_F(TruthFiles, CorruptFilesThrowIoErrorNamingFileAndProblem) {
  expectLoadFails("{\"schema_version\": 1, \"trunks\": [", "invalid JSON");
  expectLoadFails(kValid.substr(0, kValid.size() / 2), "invalid JSON");  // truncated
  expectLoadFails("not json at all", "invalid JSON");
  expectLoadFails("", "invalid JSON");
  expectLoadFails(R"({"schema_version":1,"frame":"ground"})", "trunks: missing");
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
                  "written by a newer OrchardLab (schema 3; this version reads up to 2)");
  expectLoadFails(R"({"schema_version":"1","trunks":[]})", "schema_version: expected an integer");
  expectLoadFails(R"({"schema_version":1,"frame":"sensor","trunks":[]})",
                  "frame: expected \"ground\", got \"sensor\"");
  expectLoadFails("[1, 2]", "expected a JSON object");
}

TEST_F(TruthFiles, MissingFileThrowsIoErrorNamingIt) {
  const std::string p = path("absent.json");
  try {
    loadFrameTruth(p);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), p);
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
  }
}

TEST_F(TruthFiles, SuccessfulSaveLeavesNoTemporaryFiles) {
  saveFrameTruth(sampleTruth(), path("t.json"));
  saveFrameTruth(sampleTruth(), path("t.json"));  // replace an existing file too
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TruthFiles, FailingSaveThrowsAndLeavesOtherFilesAlone) {
  saveFrameTruth(sampleTruth(), path("keep.json"));
  const std::string before = readFile(path("keep.json"));
  const std::string target = path("no-such-dir/t.json");
  try {
    saveFrameTruth(FrameTruth{}, target);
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
TEST_F(TruthFiles, FailedReplaceLeavesTargetAndNoTemporary) {
  fs::create_directory(path("t.json"));
  write(path("t.json/inside"), "x");
  EXPECT_THROW(saveFrameTruth(sampleTruth(), path("t.json")), IoError);
  EXPECT_TRUE(fs::is_directory(path("t.json")));
  EXPECT_EQ(readFile(path("t.json/inside")), "x");
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TruthFiles, SaveIntoReadOnlyDirectoryKeepsPreviousFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  saveFrameTruth(sampleTruth(), path("t.json"));
  const std::string before = readFile(path("t.json"));
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(saveFrameTruth(FrameTruth{}, path("t.json")), IoError);
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_EQ(readFile(path("t.json")), before);
  EXPECT_TRUE(othersThan("t.json").empty());
}

TEST_F(TruthFiles, SaveRefusesValuesThatCouldNotLoadBack) {
  saveFrameTruth(sampleTruth(), path("t.json"));
  const std::string before = readFile(path("t.json"));
  FrameTruth bad = sampleTruth();
  bad.trunks[1].x = std::nan("");
  EXPECT_THROW(saveFrameTruth(bad, path("t.json")), IoError);
  bad = sampleTruth();
  bad.trunks[0].diameter = -1;
  EXPECT_THROW(saveFrameTruth(bad, path("t.json")), IoError);
  EXPECT_EQ(readFile(path("t.json")), before);
}


TEST_F(TruthFiles, SchemaTwoRoundTripIsExactForEveryObjectType) {
  const FrameTruth in = fullTruth();
  saveFrameTruth(in, path("t.truth.json"));
  const FrameTruth out = loadFrameTruth(path("t.truth.json"));
  // What the sidecar keeps: the values that do not print exactly, rounded to
  // 1 mm (positions), 0.1 mm (diameters) and 0.1 px (boxes).
  FrameTruth expected = in;
  expected.trunks[1].x = 2.333;
  expected.apples[0].centre.x() = 0.033;
  expected.apples[0].box->u1 = 60.3;
  expected.rejected[0].position.y() = 0.143;
  EXPECT_TRUE(out == expected);
  ASSERT_TRUE(out.apples[0].box.has_value());
  EXPECT_FALSE(out.apples[1].box.has_value());
  EXPECT_EQ(out.apples[0].visibility, AppleVisibility::Partial);
  EXPECT_FALSE(out.apples[0].centreKnown);
  // Saving what was loaded gives the same bytes: no drift across sessions.
  saveFrameTruth(out, path("u.truth.json"));
  EXPECT_EQ(readFile(path("u.truth.json")), readFile(path("t.truth.json")));
  FrameTruth changed = in;
  changed.apples[0].box->v1 = 81;
  EXPECT_FALSE(changed == in);
  EXPECT_FALSE(out.exhaustive);
  changed = in;
  changed.exhaustive = true;
  EXPECT_FALSE(changed == in);
}

TEST_F(TruthFiles, SchemaTwoErrorsNameTheEntryAndField) {
  expectLoadFails(R"({"schema_version":2,"kind":"other"})", "kind: expected \"orchardlab-frame-truth\"");
  expectLoadFails(R"({"schema_version":2,"apples":[{"centre":[0,0],"diameter":0.07}]})",
                  "apples[0].centre: expected an array of 3 numbers");
  expectLoadFails(R"({"schema_version":2,"apples":[{"centre":[0,0,1],"diameter":0.07,"visibility":"half"}]})",
                  "apples[0].visibility: expected");
  expectLoadFails(R"({"schema_version":2,"apples":[{"centre":[0,0,1],"diameter":0.07,"box":[5,5,1,1]}]})",
                  "apples[0].box: expected [u0, v0, u1, v1]");
  expectLoadFails(R"({"schema_version":2,"rejected":[{"object":"tree","position":[0,0,0]}]})",
                  "rejected[0].object");
}

TEST_F(TruthFiles, SidecarSitsBesideTheFrame) {
  EXPECT_EQ(sidecarPathFor("/data/row1/scene_000.pcd"), "/data/row1/scene_000.truth.json");
  EXPECT_EQ(sidecarPathFor("a.b.ply"), "a.b.truth.json");
}

// A writer killed at a random moment (here: SIGKILL while it saves a large file
// over and over) must leave a file that is either the old or a new complete
// version -- never a truncated one.
TEST_F(TruthFiles, KilledWriterLeavesACompleteFile) {
  FrameTruth big = sampleTruth();
  for (int i = 0; i < 20000; ++i) big.trunks.push_back({i * 0.001, -i * 0.002, 0.1, true});
  saveFrameTruth(sampleTruth(), path("t.json"));
  const std::string before = readFile(path("t.json"));
  for (int attempt = 0; attempt < 5; ++attempt) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (;;) saveFrameTruth(big, path("t.json"));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(15 + 7 * attempt));
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    const FrameTruth now = loadFrameTruth(path("t.json"));  // throws if truncated
    EXPECT_TRUE(now.trunks.size() == big.trunks.size() || readFile(path("t.json")) == before);
  }
}

TEST_F(TruthFiles, DatasetFileRoundTripsWithRelativePaths) {
  fs::create_directories(dir_ / "row1");
  Dataset d;
  d.pipeline = "trunks";
  d.frames = {{path("row1/a.pcd"), path("row1/a.truth.json")}, {path("b.las"), path("labels/b.json")}};
  saveDataset(d, path(kDatasetFileName));
  const auto j = nlohmann::json::parse(readFile(path(kDatasetFileName)));
  EXPECT_EQ(j["frames"][0]["frame"], "row1/a.pcd");  // relative: the folder can move
  EXPECT_EQ(j["frames"][1]["truth"], "labels/b.json");
  const Dataset back = openDataset(dir_.string(), "trunks");
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_EQ(back.frames[0].frame, path("row1/a.pcd"));
  EXPECT_EQ(back.frames[1].truth, path("labels/b.json"));
  EXPECT_THROW(openDataset(dir_.string(), "apples"), IoError);  // the file says trunks
}

TEST_F(TruthFiles, FolderWithoutDatasetFileIsScannedInNameOrder) {
  for (const char* f : {"b.pcd", "a.ply", "a.truth.json", "notes.txt.bak", "c.las"}) write(path(f), "x");
  const Dataset d = openDataset(dir_.string(), "trunks");
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(fs::path(d.frames[0].frame).filename(), "a.ply");
  EXPECT_EQ(d.frames[0].truth, path("a.truth.json"));
  EXPECT_EQ(fs::path(d.frames[2].frame).filename(), "c.las");
  EXPECT_TRUE(isFrameFile("apples", "x/frame_C.png"));
  EXPECT_FALSE(isFrameFile("apples", "x/frame_D_depth_u16.png"));
  EXPECT_FALSE(isFrameFile("apples", "x/frame_C_mask.png"));
  EXPECT_FALSE(isFrameFile("trunks", "x/frame_C.png"));
}

TEST_F(TruthFiles, DatasetErrorsNameFileAndField) {
  const std::string p = path(kDatasetFileName);
  write(p, R"({"schema_version":1,"pipeline":"lidar-sonar","frames":[{"frame":"a.pcd"}]})");  // no such pipeline
  EXPECT_THROW(loadDataset(p), IoError);
  write(p, R"({"schema_version":1,"pipeline":"trunks","frames":[{"truth":"a.json"}]})");
  try {
    loadDataset(p);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("frames[0].frame: missing"), std::string::npos) << e.what();
  }
  write(p, R"({"schema_version":1,"pipeline":"trunks","frames":[]})");
  EXPECT_THROW(loadDataset(p), IoError);
  EXPECT_THROW(openDataset(path("empty-folder-that-does-not-exist"), "trunks"), IoError);
  fs::create_directory(path("empty"));
  EXPECT_THROW(openDataset(path("empty"), "trunks"), IoError);
}

TEST_F(TruthFiles, SessionRoundTripResolvesPathsAgainstTheSessionFile) {
  Session s;
  s.pipeline = "trunks";
  s.dataset = path("data");
  s.frames = {path("data/a.pcd"), path("data/b.pcd")};
  s.current = 1;
  s.params = {{"pipeline", "trunks"}, {"params", {{"t_o", 350}}}};
  s.view = {{"polar_level", 2}, {"camera", {1, 2, 3}}};
  fs::create_directory(path("project"));
  saveSession(s, path("project/work.orchardlab"));
  const auto j = nlohmann::json::parse(readFile(path("project/work.orchardlab")));
  EXPECT_EQ(j["frames"][0], "../data/a.pcd");
  const Session back = loadSession(path("project/work.orchardlab"));
  EXPECT_EQ(back.frames, s.frames);
  EXPECT_EQ(back.dataset, s.dataset);
  EXPECT_EQ(back.current, 1);
  EXPECT_EQ(back.params, s.params);
  EXPECT_EQ(back.view, s.view);
}

TEST_F(TruthFiles, CorruptOrNewerSessionIsRefusedAndLeftAlone) {
  const std::string p = path("s.orchardlab");
  for (const std::string& text : {std::string(R"({"schema_version":9,"pipeline":"trunks","frames":[]})"),
                                 std::string(R"({"schema_version":1,"pipeline":"trunks","frames":["a"],"current":4})"),
                                 std::string(R"({"schema_version":1,"pipeline":"trunks","frames":[3]})"),
                                 std::string("{\"schema_version\":1,")}) {
    write(p, text);
    EXPECT_THROW(loadSession(p), IoError) << text;
    EXPECT_EQ(readFile(p), text);
  }
}

// Files OrchardLab reads are parsed strictly: a tiny file nested 200,000
// levels deep is refused (its copies would recurse and crash), and an object
// with a key twice is refused naming the key, not read by "last one wins".
TEST(StrictJson, DeepNestingAndDuplicateKeysAreRefusedNamingTheFile) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  try {
    orchard::frameTruthFromJson("{\"schema_version\": 2, \"trunks\": " + deep + "}", "deep.truth.json");
    ADD_FAILURE() << "deep nesting accepted";
  } catch (const orchard::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("deep.truth.json: JSON nested deeper than 256"), std::string::npos) << e.what();
  }
  try {
    orchard::frameTruthFromJson(R"({"schema_version": 2, "trunks": [{"x": 1, "y": 2, "x": 3, "diameter": 0.2}]})",
                                "dup.truth.json");
    ADD_FAILURE() << "duplicate key accepted";
  } catch (const orchard::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.truth.json: JSON object has the key \"x\" twice"), std::string::npos)
        << e.what();
  }
  // The same key in two objects is fine.
  EXPECT_NO_THROW(orchard::parseJsonStrict(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", "ok.json"));
}

// The simple form the README documents for hand-written truth, without
// schema_version, was refused ("schema_version: missing"). It loads, and is
// saved back in the full form, which loads to the same truth.
TEST_F(TruthFiles, SidecarsCarryMillimetresNotFloatingPointNoise) {
  FrameTruth t;
  t.trunks = {{0.1 + 0.11, 3.0 * 0.1, 0.1 + 0.2, true}};  // 0.21000000000000002, 0.30000000000000004, ...
  AppleTruth a;
  a.centre = {-0.0001, 0.1 + 0.2, 1.0 / 3.0};
  a.diameter = 0.07 + 0.0025 + 1e-9;
  a.box = ImageBox{10.04, 20.0 / 3.0, 30, 40};
  t.apples = {a};
  saveFrameTruth(t, path("n.truth.json"));
  const std::string text = readFile(path("n.truth.json"));
  for (const char* noise : {"0.21000000000000002", "0.30000000000000004", "0.333333", "0.0725000", "6.666", "-0.0,", "e-05"})
    EXPECT_EQ(text.find(noise), std::string::npos) << noise << " in:\n" << text;
  for (const char* kept : {"0.21", "0.3", "0.333", "0.0725", "6.7", "10.0"})
    EXPECT_NE(text.find(kept), std::string::npos) << kept << " not in:\n" << text;
  const FrameTruth back = loadFrameTruth(path("n.truth.json"));
  EXPECT_EQ(back.trunks[0].x, 0.21);
  EXPECT_EQ(back.trunks[0].diameter, 0.3);
  EXPECT_EQ(back.apples[0].centre.x(), 0.0);
  EXPECT_EQ(back.apples[0].diameter, 0.0725);
  // And loading back what was saved saves the same bytes.
  saveFrameTruth(back, path("m.truth.json"));
  EXPECT_EQ(readFile(path("m.truth.json")), text);
}

TEST(FrameTruthJson, SimpleHandWrittenFormLoadsAndIsSavedInTheFullForm) {
  const FrameTruth trunks =
      frameTruthFromJson(R"({"trunks": [{"x": 4.1, "y": -1.2, "diameter": 0.18}]})", "mine.truth.json");
  ASSERT_EQ(trunks.trunks.size(), 1u);
  EXPECT_DOUBLE_EQ(trunks.trunks[0].x, 4.1);
  EXPECT_DOUBLE_EQ(trunks.trunks[0].diameter, 0.18);
  EXPECT_TRUE(trunks.trunks[0].visible);
  EXPECT_TRUE(trunks.exhaustive);
  const FrameTruth apples =
      frameTruthFromJson(R"({"apples": [{"centre": [0.05, -0.1, 1.3], "diameter": 0.074}]})", "fruit.truth.json");
  ASSERT_EQ(apples.apples.size(), 1u);
  EXPECT_DOUBLE_EQ(apples.apples[0].centre.z(), 1.3);
  for (const FrameTruth* t : {&trunks, &apples}) {
    const std::string saved = frameTruthToJson(*t, "saved.truth.json");
    EXPECT_EQ(nlohmann::json::parse(saved)["schema_version"], kFrameTruthSchemaVersion) << saved;
    EXPECT_EQ(frameTruthFromJson(saved, "saved.truth.json"), *t);
  }
  // Not every JSON file is truth: without any list, the old message stays.
  try {
    frameTruthFromJson(R"({"x": 1})", "other.json");
    ADD_FAILURE() << "a file with no lists accepted as truth";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version: missing"), std::string::npos) << e.what();
  }
}
