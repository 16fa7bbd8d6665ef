// `run --pipeline ID` and the alias `ID run` are one command: on a real GRAP
// frame the apple detections are identical, and the pipeline is inferred
// from a colour image.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "realdata.h"

#ifdef ORCHARD_CLI
TEST(RealdataCli, AppleRunAndItsAliasGiveTheSameApplesOnAGrapFrame) {
  ORCHARD_REQUIRE_DATA(dir, "grap-azurekinect-apples");
  const std::string frame = dir + "/20210927_121804_k_r2_e_000_150_138_2_0_C.png";
  const std::string a = ::testing::TempDir() + "/grap_run.json", b = ::testing::TempDir() + "/grap_alias.json",
                    c = ::testing::TempDir() + "/grap_inferred.json";
  for (const auto& [args, out] : {std::pair{"run --pipeline apples ", a}, {"apples run ", b}, {"run ", c}}) {
    const auto r = orchard::testing::runCli(ORCHARD_CLI, std::string(args) + frame + " --out " + out);
    ASSERT_EQ(r.status, 0) << args << r.output;
    EXPECT_NE(r.output.find("Apple detection performance"), std::string::npos) << "GRAP truth found beside the frame";
  }
  const auto read = [](const std::string& p) { return nlohmann::json::parse(std::ifstream(p)); };
  const auto ja = read(a), jb = read(b), jc = read(c);
  ASSERT_FALSE(ja["frames"][0]["apples"].empty());
  EXPECT_EQ(ja["frames"][0]["apples"], jb["frames"][0]["apples"]);
  EXPECT_EQ(ja["frames"][0]["apples"], jc["frames"][0]["apples"]);
  EXPECT_EQ(jc["pipeline"], "apples");
  EXPECT_EQ(ja["frames"][0]["evaluation"], jb["frames"][0]["evaluation"]);
}
#endif
