// The CLI against hostile and unlucky input, end to end: memory bombs under
// an address-space limit, a bad frame in a batch, standard output on a full
// disk, numbers that are not what they seem. Each test is a defect a review
// with 363 bad inputs found (issue "Hardening"), and failed before the fix.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "test_temp.h"

#ifdef ORCHARD_CLI
namespace {

namespace fs = std::filesystem;
using orchard::testing::CliRun;

CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }

std::string tmp(const std::string& name) { return orchard::testing::scratchPath("orchard_cli_hardening", name); }

void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

using orchard::testing::runShell;

// ASan reserves terabytes of address space, so `ulimit -v` cannot apply to
// a sanitized binary; there the refusal is still checked, without the limit.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// The CLI under a 1 GB address-space limit.
CliRun cliWithin1Gb(const std::string& args) {
  const std::string limit = kSanitized ? "" : "ulimit -v 1048576; ";
  return runShell("sh -c '" + limit + ORCHARD_CLI + " " + args + "' 2>&1");
}

void put(std::string& s, std::size_t at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

const std::string& sceneCloud() {
  static const std::string path = [] {
    const std::string p = tmp("scene.pcd");
    const CliRun r = cli("synth orchard --preset plum-winter --seed 11 --width 320 --height-px 180 --out " + p);
    EXPECT_EQ(r.status, 0) << r.output;
    return p;
  }();
  return path;
}

}  // namespace

// Two tiny files that took 4.3 GB and 6.35 GB: now each is answered at once,
// under 1 GB, with one line naming the file (exit 2, not bad_alloc's 3).
TEST(CliHardening, MemoryBombsAreAnsweredWithinOneGigabyte) {
  std::string las(227 + 65535, '\0');
  std::memcpy(&las[0], "LASF", 4);
  las[24] = 1, las[25] = 2;
  put(las, 94, 227, 2), put(las, 96, 227, 4), put(las, 105, 65535, 2), put(las, 107, 1, 4);
  const double scale = 0.01;
  std::uint64_t bits;
  std::memcpy(&bits, &scale, 8);
  for (int a = 0; a < 3; ++a) put(las, 131 + 8 * a, bits, 8);
  writeBytes(tmp("bomb.las"), las);
  CliRun r = cliWithin1Gb("run " + tmp("bomb.las"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bomb.las: ground plane: the cloud has fewer than 3 valid points"), std::string::npos)
      << r.output;

  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 200000000\nHEIGHT 1\n"
                    "POINTS 200000000\nDATA binary_compressed\n";
  std::string block(8 + 3000, '\0');
  put(block, 0, 3000, 4), put(block, 4, 2400000000ull, 4);
  writeBytes(tmp("bomb.pcd"), pcd + block);
  r = cliWithin1Gb("run " + tmp("bomb.pcd"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bomb.pcd: corrupt: 3000 compressed bytes cannot expand"), std::string::npos) << r.output;
}

// One bad cloud aborted a three-frame run with no results for the good ones.
TEST(CliHardening, ABadFrameInAThreeFrameRunIsRecordedAndTheOthersRun) {
  const std::string good = sceneCloud(), again = tmp("again.pcd"), bad = tmp("cut.pcd"), out = tmp("three.json");
  fs::copy_file(good, again, fs::copy_options::overwrite_existing);
  {
    std::ifstream in(good, std::ios::binary);
    std::string head(400, '\0');
    in.read(head.data(), 400);
    writeBytes(bad, head);
  }
  CliRun r = cli("run " + good + " " + bad + " " + again + " --no-gt --out " + out);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("cut.pcd (frame 2 of 3): truncated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 of 3 frames failed"), std::string::npos) << r.output;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["frames"].size(), 3u) << j.dump(1);
  EXPECT_FALSE(j["frames"][0]["detections"].empty());
  EXPECT_EQ(j["frames"][1]["file"], bad);
  EXPECT_NE(j["frames"][1]["error"].get<std::string>().find("frame 2 of 3"), std::string::npos);
  EXPECT_EQ(j["frames"][2]["detections"], j["frames"][0]["detections"]);
  EXPECT_EQ(j["failed"], 1);

  // The old behaviour on request: stop at the first failure, exit 2.
  r = cli("run " + good + " " + bad + " " + again + " --no-gt --fail-fast --out " + tmp("fast.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cut.pcd (frame 2 of 3): truncated"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp("fast.json")));

  // eval scores the frames that ran and says one failed.
  const std::string gt = tmp("scene.truth.json");
  ASSERT_EQ(cli("synth orchard --preset plum-winter --seed 11 --width 320 --height-px 180 --out " + tmp("scene.pcd") +
                " --gt " + gt).status, 0);
  r = cli("eval " + good + " " + bad + " --gt " + gt + " --gt " + gt);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("(1 of 2 frames annotated)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| Precision |"), std::string::npos) << r.output;
}

// A pipeline error of a single frame names the file too.
TEST(CliHardening, APipelineErrorNamesTheFrame) {
  const std::string empty = tmp("flat.xyz");
  writeBytes(empty, "1 0 0\n2 0 0\n");
  const CliRun r = cli("run " + empty);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("flat.xyz: ground plane:"), std::string::npos) << r.output;
}

// `--out -` into a full disk exited 0 with nothing written.
TEST(CliHardening, StandardOutputOnAFullDiskExitsNonZero) {
  for (const std::string out : {" --out -", ""}) {
    const CliRun r = runShell(std::string(ORCHARD_CLI) + " run " + sceneCloud() + " --no-gt" + out + " 2>&1 >/dev/full");
    EXPECT_EQ(r.status, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find("standard output: write failed: No space left on device"), std::string::npos) << r.output;
  }
  // /dev/stdout is standard output, for any user (no temporary in /dev).
  const CliRun ok = cli("run " + sceneCloud() + " --no-gt --out /dev/stdout");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("\"frames\""), std::string::npos) << ok.output;
}

// `--seed -5` ran with seed 1; `--seed 0x10` would be 16.
TEST(CliHardening, SeedMustBeADecimalNumberInRange) {
  for (const std::string seed : {"-5", "0x10", "2.5", "seven"}) {
    const CliRun r = cli("run " + sceneCloud() + " --no-gt --seed " + seed);
    EXPECT_EQ(r.status, 2) << seed << ": " << r.output;
    EXPECT_NE(r.output.find("--seed: parameter 'seed': "), std::string::npos) << seed << ": " << r.output;
  }
  EXPECT_EQ(cli("run " + sceneCloud() + " --no-gt --seed 16").status, 0);
}

// CLI11 itself read 0x2 as 2, and -5 into an unsigned option as 2^64 - 5.
TEST(CliHardening, EveryNumericOptionTakesDecimalNumbersOnly) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"run " + sceneCloud() + " --no-gt --repeat 0x2", "--repeat: '0x2' is not a decimal number"},
                        Case{"run " + sceneCloud() + " --no-gt --match-radius 0x1", "--match-radius: '0x1' is not a decimal"},
                        Case{"demo trunks --scene-seed -5", "--scene-seed: '-5' is not a decimal number of 0 or more"}}) {
    const CliRun r = cli(c.args);
    EXPECT_NE(r.status, 0) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_EQ(cli("run " + sceneCloud() + " --no-gt --repeat 2 --match-radius 0.5").status, 0);
}

// A directory given to `apples run` said "frame not found".
TEST(CliHardening, ADirectoryWithoutFramesIsCalledADirectory) {
  const std::string dir = tmp("no_frames_here");
  fs::create_directories(dir);
  for (const std::string cmd : {"apples run ", "run ", "eval "}) {
    const CliRun r = cli(cmd + dir);
    EXPECT_EQ(r.status, 2) << cmd << r.output;
    EXPECT_NE(r.output.find("no_frames_here: it is a directory, and none of its files is a frame of the"),
              std::string::npos)
        << cmd << r.output;
  }
}

// PCL printed its own lines before ours on corrupt data; one line remains.
TEST(CliHardening, CorruptCloudGivesExactlyOneLine) {
  writeBytes(tmp("garbled.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n1 2 3\n1 x 3\n4 5 6\n");
  const CliRun r = cli("run " + tmp("garbled.ply"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, "orchardlab-cli: error: " + tmp("garbled.ply") + ": line 9: 'x' is not a number\n");
}

#endif  // ORCHARD_CLI
