#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework/errors.h"
#include "framework/params.h"

using namespace orchard;

TEST(Params, RejectsOutOfRangeNamingKeyValueAndRange) {
  ParamSet p({ParamSpec::real("t_p", "T_p", 0.25, 0.01, 2, 0.01, "m", "")});
  try {
    p.set("t_p", 5);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t_p"), std::string::npos) << m;
    EXPECT_NE(m.find("5"), std::string::npos) << m;
    EXPECT_NE(m.find("[0.01, 2]"), std::string::npos) << m;
  }
  EXPECT_DOUBLE_EQ(p.real("t_p"), 0.25);
}
