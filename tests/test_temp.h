#pragma once
// A scratch folder per test binary and suite: TempDir()/<suite>_<pid>/, made
// on first use, so parallel test runs never share files. Removed when the
// test binary exits (a suite's thousand runs left thousands in /tmp); set
// ORCHARD_KEEP_SCRATCH=1 to keep them to look into.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

namespace orchard::testing {

class ScratchDirs {
 public:
  void add(const std::filesystem::path& d) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.insert(d);
  }
  ~ScratchDirs() {
    if (std::getenv("ORCHARD_KEEP_SCRATCH")) return;
    std::error_code ignored;  // a folder already gone, or still open: left
    for (const auto& d : dirs_) std::filesystem::remove_all(d, ignored);
  }

 private:
  std::mutex mutex_;
  std::set<std::filesystem::path> dirs_;
};

inline ScratchDirs& scratchDirs() {
  static ScratchDirs dirs;  // one per binary (an inline function's static)
  return dirs;
}

inline std::filesystem::path scratchDir(const std::string& suite) {
  std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / (suite + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  scratchDirs().add(d);
  return d;
}

inline std::string scratchPath(const std::string& suite, const std::string& name) {
  return (scratchDir(suite) / name).string();
}

}  // namespace orchard::testing
