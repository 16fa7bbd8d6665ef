#pragma once
// A scratch folder per test binary and suite: TempDir()/<suite>_<pid>/, made
// on first use, so parallel test runs never share files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace orchard::testing {

inline std::filesystem::path scratchDir(const std::string& suite) {
  std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / (suite + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string scratchPath(const std::string& suite, const std::string& name) {
  return (scratchDir(suite) / name).string();
}

}  // namespace orchard::testing
