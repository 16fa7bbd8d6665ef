#pragma once
// Forty small synthetic orchard frames with their ground truth, written once
// per CLI binary into the test temp folder and shared by the batch tests:
// gtest_discover_tests runs every test in a process of its own, so a
// per-suite fixture would render them again for each. An flock keeps two
// test processes from rendering them at once; a marker file says they are
// complete (a killed render is redone).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace orchard::testing {

// Seeds 101-140, every Table I layout in turn, 640x360 (a batch of them runs
// in about 2 s): a folder dataset, each frame's sidecar beside it.
inline std::string batchFrames(const std::string& cli) {
  namespace fs = std::filesystem;
  struct stat st {};
  ::stat(cli.c_str(), &st);
  const fs::path dir = fs::path(::testing::TempDir()) / ("orchard_batch_frames_" + std::to_string(st.st_mtime));
  const std::string lock = dir.string() + ".lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ::flock(fd, LOCK_EX);
  if (!fs::exists(dir / "complete")) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const char* presets[] = {"plum-winter", "plum-spring", "walnut-spring", "almond-spring", "walnut-winter"};
    std::string script = "set -e\n";
    for (int i = 0; i < 40; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%02d", i);
      const std::string stem = (dir / name).string();
      script += "echo \"" + cli + " synth orchard --preset " + presets[i % 5] + " --seed " + std::to_string(101 + i) +
                " --width 640 --height-px 360 --out " + stem + ".pcd --gt " + stem + ".truth.json\"\n";
    }
    // Two at a time (the machine's cores), by GNU parallel when it is here.
    const std::string jobs = (dir / "render.sh").string();
    std::ofstream(jobs) << script;
    const std::string runner = runShell("command -v parallel").status == 0 ? "parallel -j2 --halt now,fail=1"
                                                                            : "bash";
    const CliRun r = runShell("bash " + jobs + " | " + runner + " > " + (dir / "render.log").string() + " 2>&1");
    if (r.status == 0) std::ofstream(dir / "complete") << "40\n";
  }
  ::flock(fd, LOCK_UN);
  ::close(fd);
  return dir.string();
}

// The figures of an `eval` output: its table rows and the position error
// line, which two runs that score alike print alike.
inline std::string evalFigures(const std::string& output) {
  std::istringstream in(output);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("|", 0) == 0 || line.rfind("Position error", 0) == 0) out += line + "\n";
  return out;
}

}  // namespace orchard::testing
