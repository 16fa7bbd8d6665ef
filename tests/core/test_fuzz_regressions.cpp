// Inputs the fuzz targets (tests/fuzz) found, fed to the same readers in the
// normal test suite: each must be refused with an orchard::Error (or read),
// never crash or reach undefined behaviour. The bytes are the minimized
// reproducers in tests/fuzz/regressions/<target>/, which the fuzz build also
// replays (ctest -L fuzz).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "annotation/session.h"
#include "framework/errors.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

std::string regression(const std::string& target, const std::string& name) {
  const fs::path p = fs::path(ORCHARD_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / target / name;
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in) << p;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The reproducer under the file name the reader expects, in a fresh folder.
std::string asFile(const std::string& bytes, const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("orchard_fuzz_regr_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

}  // namespace

// fuzz_session: "current": 1e300 with an empty frame list passed the bound
// check and was cast to int (UBSan: outside the range of int).
TEST(FuzzRegressions, SessionCurrentFarOutOfRangeIsRefused) {
  const std::string path =
      asFile(regression("session", "current-1e300-no-frames.orchardlab"), "work.orchardlab");
  try {
    loadSession(path);
    FAIL() << "a current frame index of 1e300 was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("current"), std::string::npos) << e.what();
  }
}
