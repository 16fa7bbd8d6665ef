// `batch` under the engines labs run it with, end to end: GNU parallel on a
// workstation (with a shard killed and resumed), a Slurm job array on a
// single-node Slurm the test starts, and memory that does not grow with the
// number of frames. Not run under the sanitizers (.ci/sanitize): they test
// the processes around the batch, whose code CliBatch.* covers there.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "batch_frames.h"
#include "cli_run.h"
#include "test_temp.h"

#ifdef ORCHARD_CLI
namespace {

namespace fs = std::filesystem;
using orchard::testing::CliRun;
using orchard::testing::runShell;

CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }
std::string tmp(const std::string& name) { return orchard::testing::scratchPath("orchard_cli_batch_engines", name); }


std::size_t entries(const std::string& batchDir, const std::string& indexFile) {
  std::ifstream in(batchDir + "/" + indexFile);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Forty frames, four shards under `parallel -j4`; shard 2 is killed (SIGKILL)
// once it has written two frames, then resumed; the merged results score
// exactly as one `eval` of the whole dataset.
TEST(CliBatchEngines, FortyFramesAsFourShardsUnderGnuParallelKilledResumedAndMerged) {
  if (runShell("command -v parallel").status != 0) {
    if (inCi()) FAIL() << "GNU parallel is not installed (.ci/deps installs it)";
    GTEST_SKIP() << "GNU parallel is not installed (Debian: apt-get install parallel)";
  }
  const std::string dataset = orchard::testing::batchFrames(ORCHARD_CLI), out = tmp("parallel");
  fs::remove_all(out);
  const CliRun whole = cli("eval " + dataset + " --seed 7");
  ASSERT_EQ(whole.status, 0) << whole.output;
  ASSERT_NE(whole.output.find("(40 of 40 frames annotated)"), std::string::npos) << whole.output;

  // The script is a file, so that the pattern pkill looks for is on no
  // command line but the shard's own.
  const std::string script = tmp("parallel.sh");
  std::ofstream(script) << "cli='" ORCHARD_CLI "'\n"
                        << "parallel -j4 \"$cli batch " << dataset << " --out " << out
                        << " --seed 7 --shard {}/4\" ::: 0 1 2 3 > " << tmp("parallel.log") << " 2>&1 &\n"
                        << "jobs=$!\n"
                        << "victim=2\n"
                        << "until [ \"$(cat " << out << "/index-$victim-of-4.jsonl 2>/dev/null | wc -l)\" -ge 2 ]; do"
                        << " sleep 0.002; done\n"
                        << "pkill -KILL -f -- \"--shard $victim/4\"\n"
                        << "wait $jobs\n"
                        << "echo \"parallel exit $?\"\n";
  CliRun r = runShell("timeout 120 bash " + script);
  EXPECT_NE(r.output.find("parallel exit 1"), std::string::npos) << r.output;  // one job failed: the killed one
  const std::size_t beforeResume = entries(out, "index-2-of-4.jsonl");
  ASSERT_GE(beforeResume, 2u);
  ASSERT_LT(beforeResume, 10u) << "shard 2 finished before it was killed; the test did not kill it mid-run";
  for (int s : {0, 1, 3}) EXPECT_EQ(entries(out, "index-" + std::to_string(s) + "-of-4.jsonl"), 10u) << s;

  r = cli("merge " + out + " --out " + tmp("parallel_half.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;

  // Resumed as the user would: the same command line with --resume.
  r = runShell("parallel -j4 \"" ORCHARD_CLI " batch " + dataset + " --out " + out +
               " --seed 7 --resume --shard {}/4\" ::: 2 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(" + std::to_string(10 - beforeResume) + " run now, " + std::to_string(beforeResume) +
                          " already done, 0 failed)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(entries(out, "index-2-of-4.jsonl"), 10u);

  r = cli("merge " + out + " --out " + tmp("parallel.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("merged 40 frames of 1 folder"), std::string::npos) << r.output;
  r = cli("eval --results " + tmp("parallel.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_FALSE(orchard::testing::evalFigures(whole.output).empty());
  EXPECT_EQ(orchard::testing::evalFigures(r.output), orchard::testing::evalFigures(whole.output)) << r.output << "\n---\n" << whole.output;
}

// The job array script of resources/slurm on a Slurm the test starts: four
// tasks, then merge and eval as above.
TEST(CliBatchEngines, ASlurmJobArrayRunsTheSameBatchOnASingleNode) {
  const std::string dataset = orchard::testing::batchFrames(ORCHARD_CLI), out = tmp("slurm");
  fs::remove_all(out);
  const std::string sbatch = ORCHARD_SOURCE_DIR "/resources/slurm/orchardlab-batch.sbatch";
  const std::string slurm = ORCHARD_SOURCE_DIR "/tests/engines/single_node_slurm.sh";
  const CliRun r = runShell("cd " + tmp("") + " && ORCHARDLAB_CLI='" ORCHARD_CLI "' bash " + slurm + " " +
                            tmp("slurm_daemons") + " sbatch --wait --array=0-3 " + sbatch + " " + dataset + " " + out +
                            " --seed 7 2>&1");
  if (r.status == 77) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.status, 0) << r.output;
  for (int s = 0; s < 4; ++s) EXPECT_EQ(entries(out, "index-" + std::to_string(s) + "-of-4.jsonl"), 10u) << s;
  const CliRun merge = cli("merge " + out + " --out " + tmp("slurm.json"));
  ASSERT_EQ(merge.status, 0) << merge.output;
  const CliRun scored = cli("eval --results " + tmp("slurm.json"));
  const CliRun whole = cli("eval " + dataset + " --seed 7");
  ASSERT_EQ(scored.status, 0) << scored.output;
  ASSERT_EQ(whole.status, 0) << whole.output;
  EXPECT_EQ(orchard::testing::evalFigures(scored.output), orchard::testing::evalFigures(whole.output));
}

// Peak RSS of a child process (kB), by wait4.
long peakKilobytes(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? usage.ru_maxrss : -1;
}

// A batch holds one frame at a time: 200 frames peak where 40 do.
TEST(CliBatchEngines, MemoryDoesNotGrowWithTheNumberOfFrames) {
  const std::string dataset = orchard::testing::batchFrames(ORCHARD_CLI);
  // 200 frames: the 40 five times over, as links (a batch sees 200 files).
  const std::string many = tmp("many");
  fs::remove_all(many);
  fs::create_directories(many);
  for (int i = 0; i < 200; ++i) {
    char name[32], target[32];
    std::snprintf(name, sizeof name, "/f%03d", i);
    std::snprintf(target, sizeof target, "/frame_%02d", i % 40);
    fs::create_symlink(dataset + target + ".pcd", many + name + ".pcd");
    fs::create_symlink(dataset + target + ".truth.json", many + name + ".truth.json");
  }
  const long forty = peakKilobytes(std::string(ORCHARD_CLI) + " batch " + dataset + " --progress none --out " +
                                   tmp("forty") + " > /dev/null 2>&1");
  const long hundreds = peakKilobytes(std::string(ORCHARD_CLI) + " batch " + many + " --progress none --out " +
                                      tmp("two_hundred") + " > /dev/null 2>&1");
  ASSERT_GT(forty, 0);
  ASSERT_GT(hundreds, 0);
  std::cout << "peak RSS: 40 frames " << forty / 1024 << " MB, 200 frames " << hundreds / 1024 << " MB\n";
  EXPECT_LT(hundreds, forty + forty / 10 + 4096) << "the batch holds what it ran";
}

}  // namespace
#endif
