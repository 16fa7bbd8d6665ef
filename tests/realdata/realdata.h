#pragma once
// Locating the real recordings in ORCHARD_DATA_DIR (../shared/data). Locally a
// missing folder skips the test, so a checkout without the data still passes;
// under CI=true it fails, so CI can never go green by silently skipping.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>

#ifndef ORCHARD_DATA_DIR
#error "ORCHARD_DATA_DIR must be defined by the build (tests/CMakeLists.txt)"
#endif

namespace orchard::realdata {

inline bool onCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

// ORCHARD_DATA_DIR/sub when that folder exists. Otherwise "", after recording
// a failure when running under CI=true; use ORCHARD_REQUIRE_DATA in tests.
inline std::string dataDir(const std::string& sub) {
  const std::string dir = std::string(ORCHARD_DATA_DIR) + "/" + sub;
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return dir;
  if (onCi()) ADD_FAILURE() << "real-data folder missing (CI=true makes this a failure): " << dir;
  return "";
}

}  // namespace orchard::realdata

// Declares `var` = the data folder `sub`, or leaves the test: skipped locally,
// failed (by dataDir) under CI. A macro because GTEST_SKIP must run in the
// test body itself to end the test.
#define ORCHARD_REQUIRE_DATA(var, sub)                                            \
  const std::string var = ::orchard::realdata::dataDir(sub);                      \
  if (var.empty()) {                                                              \
    if (::orchard::realdata::onCi()) return;                                      \
    GTEST_SKIP() << "real data not found: " << ORCHARD_DATA_DIR << "/" << (sub);  \
  }
