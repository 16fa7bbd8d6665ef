// `batch` and `merge` end to end on the CLI binary: shards that cover every
// frame once, a batch folder that is never overwritten nor mixed with other
// parameters, a progress bar on a terminal and plain lines in a log, and
// merged shards scored exactly as one unsharded `eval`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "batch/shard.h"
#include "batch_frames.h"
#include "cli_run.h"
#include "framework/errors.h"
#include "test_temp.h"

namespace {

namespace fs = std::filesystem;
using orchard::testing::CliRun;

TEST(Shard, EveryFrameFallsInExactlyOneShard) {
  for (std::size_t n : {1u, 3u, 8u})
    for (std::size_t total : {0u, 1u, 7u, 40u}) {
      std::size_t counted = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const orchard::Shard s = orchard::parseShard(std::to_string(i) + "/" + std::to_string(n));
        std::size_t mine = 0;
        for (std::size_t f = 0; f < total; ++f) mine += s.contains(f);
        EXPECT_EQ(mine, s.framesOf(total)) << s.text() << " of " << total;
        counted += mine;
      }
      EXPECT_EQ(counted, total);
    }
  for (const char* bad : {"", "3", "1/0", "4/4", "-1/4", "1/4/2", "0x1/4", "1 /4", "a/b"})
    EXPECT_THROW(orchard::parseShard(bad), orchard::ParamError) << bad;
  try {
    orchard::parseShard("4/4");
  } catch (const orchard::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
  }
}

#ifdef ORCHARD_CLI
CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }
std::string tmp(const std::string& name) { return orchard::testing::scratchPath("orchard_cli_batch", name); }


std::string frames(const std::string& dir, int count) {
  std::string out;
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%02d.pcd", i);
    out += " " + dir + name;
  }
  return out;
}

TEST(CliBatch, ThreeShardsMergedScoreAsOneEval) {
  const std::string dir = orchard::testing::batchFrames(ORCHARD_CLI), out = tmp("three"), merged = tmp("three.json");
  const std::string six = frames(dir, 6);
  const CliRun whole = cli("eval" + six + " --seed 7");
  ASSERT_EQ(whole.status, 0) << whole.output;
  for (int i = 0; i < 3; ++i) {
    const CliRun r = cli("batch" + six + " --seed 7 --progress none --out " + out + " --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("shard " + std::to_string(i) + "/3 of 6 frames: 2 frames (2 run now, 0 already done"),
              std::string::npos)
        << r.output;
  }
  CliRun r = cli("merge " + out + " --out " + merged);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(merged);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["frames"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(j["frames"][i]["index"], i);  // in frame order, whichever shard ran it
    EXPECT_TRUE(j["frames"][i].contains("truth"));
  }
  EXPECT_EQ(j["params"]["seed"], 7);
  r = cli("eval --results " + merged);
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_FALSE(orchard::testing::evalFigures(whole.output).empty()) << whole.output;
  EXPECT_EQ(orchard::testing::evalFigures(r.output), orchard::testing::evalFigures(whole.output)) << r.output << "\n---\n" << whole.output;
}

// Not only the trunks: a batch of the apple pipeline merges and scores too.
TEST(CliBatch, AnAppleBatchMergedScoresAsOneEval) {
  const std::string dir = tmp("apple_frames/"), out = tmp("apple_batch");
  for (int seed : {3, 4}) ASSERT_EQ(cli("synth apples --seed " + std::to_string(seed) + " --out " + dir).status, 0);
  const CliRun whole = cli("eval " + dir + " --pipeline apples");
  ASSERT_EQ(whole.status, 0) << whole.output;
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(cli("batch " + dir + " --pipeline apples --progress none --out " + out + " --shard " + std::to_string(i) + "/2")
                  .status,
              0);
  ASSERT_EQ(cli("merge " + out + " --out " + tmp("apples.json")).status, 0);
  const CliRun r = cli("eval --results " + tmp("apples.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto table = [](const std::string& s) { return s.substr(s.find("| | Total fruits")); };
  ASSERT_NE(whole.output.find("| | Total fruits"), std::string::npos) << whole.output;
  EXPECT_EQ(table(r.output), table(whole.output)) << r.output << "\n---\n" << whole.output;
}

TEST(CliBatch, AFolderIsNeverOverwrittenNorMixedWithOtherParameters) {
  const std::string dir = orchard::testing::batchFrames(ORCHARD_CLI), out = tmp("guarded");
  const std::string four = frames(dir, 4);
  CliRun r = cli("batch" + four + " --seed 7 --progress none --out " + out + " --shard 0/2");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string entry = out + "/frames/000000.json";
  ASSERT_TRUE(fs::exists(entry));
  const auto written = fs::last_write_time(entry);
  // The same shard again without --resume: refused, nothing touched.
  r = cli("batch" + four + " --seed 7 --progress none --out " + out + " --shard 0/2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(out + ": already holds results of shard 0/2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(entry), written);
  // With --resume: nothing left to run.
  r = cli("batch" + four + " --seed 7 --progress none --out " + out + " --shard 0/2 --resume");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(0 run now, 2 already done, 0 failed)"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(entry), written);
  // Another seed, another frame list: another batch, refused by name.
  r = cli("batch" + four + " --seed 8 --progress none --out " + out + " --shard 1/2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(out + "/batch.json: holds another batch (parameter seed: 8 in this run, 7 in the folder)"),
            std::string::npos)
      << r.output;
  r = cli("batch" + frames(dir, 3) + " --seed 7 --progress none --out " + out + " --shard 1/2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("3 frames in this run, 4 in the folder"), std::string::npos) << r.output;
  // Half a batch does not merge: it names the frames and the way on.
  r = cli("merge " + out + " --out " + tmp("half.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("2 of 4 frames have no result (frame 1, 3)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp("half.json")));
  // A folder of another batch is not merged with it.
  const std::string other = tmp("guarded_other");
  ASSERT_EQ(cli("batch" + four + " --seed 8 --progress none --out " + other).status, 0);
  r = cli("merge " + out + " " + other + " --out " + tmp("mixed.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(other + ": is another batch than " + out + " (parameter seed"), std::string::npos)
      << r.output;
  EXPECT_EQ(cli("batch" + four + " --out " + tmp("x") + " --shard 2/2").status, 2);
  EXPECT_FALSE(fs::exists(tmp("x")));
}

std::string withoutDate(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("# date: ", 0) != 0) out += line + "\n";
  return out;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// A sweep as three tasks of one value in three: gathered, the very CSV of
// one unsharded sweep (but its date); parts of other sweeps are refused.
TEST(CliBatch, AShardedSweepMergesToTheUnshardedCsv) {
  const std::string dir = orchard::testing::batchFrames(ORCHARD_CLI), three = frames(dir, 3);
  const std::string sweep = " --param t_o --range 50:400:50 --seed 3";
  CliRun r = cli("sweep" + three + sweep + " --out " + tmp("sweep.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::string parts;
  for (int i = 0; i < 3; ++i) {
    const std::string part = tmp("sweep_" + std::to_string(i) + ".csv");
    r = cli("sweep" + three + sweep + " --shard " + std::to_string(i) + "/3 --out " + part);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(readText(part).find("# shard: " + std::to_string(i) + "/3\n"), std::string::npos);
    parts = " " + part + parts;  // in reverse: the merge orders the rows by value
  }
  r = cli("merge --sweep" + parts + " --out " + tmp("sweep_merged.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string whole = readText(tmp("sweep.csv"));
  ASSERT_NE(whole.find("\n400,"), std::string::npos) << whole;
  EXPECT_EQ(withoutDate(readText(tmp("sweep_merged.csv"))), withoutDate(whole));
  // A missing shard, and a part of a sweep with another seed.
  r = cli("merge --sweep " + tmp("sweep_0.csv") + " " + tmp("sweep_2.csv") + " --out " + tmp("sweep_bad.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("shard 1/3 of this sweep is not among the parts given"), std::string::npos) << r.output;
  ASSERT_EQ(cli("sweep" + three + " --param t_o --range 50:400:50 --seed 4 --shard 1/3 --out " + tmp("sweep_x.csv"))
                .status,
            0);
  r = cli("merge --sweep " + tmp("sweep_0.csv") + " " + tmp("sweep_x.csv") + " " + tmp("sweep_2.csv") + " --out " +
          tmp("sweep_bad.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(tmp("sweep_x.csv") + ": is another sweep than " + tmp("sweep_0.csv")), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp("sweep_bad.csv")));
}

TEST(CliBatch, ProgressIsABarOnATerminalAndPlainLinesInALog) {
  const std::string dir = orchard::testing::batchFrames(ORCHARD_CLI);
  const std::string eight = frames(dir, 8);
  // A log: one line per tenth of the frames and one at the end, no \r.
  const std::string log = tmp("progress.log");
  CliRun r = orchard::testing::runShell(std::string(ORCHARD_CLI) + " batch" + eight + " --out " + tmp("lines") +
                                        " 2> " + log);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(log);
  const std::string lines((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(lines.find('\r'), std::string::npos) << lines;
  EXPECT_NE(lines.find("batch 0/1: 1/8 frames, "), std::string::npos) << lines;
  EXPECT_NE(lines.find("frames/s, ETA "), std::string::npos) << lines;
  EXPECT_NE(lines.find("batch 0/1: 8/8 frames, "), std::string::npos) << lines;
  // A terminal (script(1) gives the command a pseudo-terminal): a bar redrawn
  // in place, ending with the whole count.
  if (orchard::testing::runShell("command -v script").status != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string typescript = tmp("progress.typescript");
  r = orchard::testing::runShell("script -qec '" + std::string(ORCHARD_CLI) + " batch" + eight + " --out " +
                                 tmp("bar") + "' " + typescript);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream tin(typescript);
  const std::string bar((std::istreambuf_iterator<char>(tin)), {});
  EXPECT_NE(bar.find("\rbatch 0/1 [#"), std::string::npos) << bar;
  EXPECT_NE(bar.find("[##############################] 8/8 frames"), std::string::npos) << bar;
}
#endif

}  // namespace
