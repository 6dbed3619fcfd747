#include "gk/common/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gk {

// Quotes, backslashes and control bytes are escaped, so a path with them is still one string.
TEST(Json, StringsAreEscaped) {
  EXPECT_EQ(jsonString("plain"), "\"plain\"");
  EXPECT_EQ(jsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(jsonString(std::string("t\n\x01", 3)), "\"t\\u000a\\u0001\"");
  EXPECT_FALSE(jsonSyntaxError(jsonString("a\"b\\c\n")));
}

// Numbers that are not finite are null, which JSON has, not nan or inf, which it has not.
TEST(Json, NonFiniteNumbersAreNull) {
  EXPECT_EQ(jsonNumber(1.5, 3), "1.500");
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::quiet_NaN(), 3), "null");
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity(), 3), "null");
  EXPECT_EQ(jsonNumber(-std::numeric_limits<double>::infinity(), 3), "null");
}

// The check refuses what the old writers produced (issue 18 item 9) and says where.
TEST(Json, SyntaxCheckRefusesInvalidFiles) {
  EXPECT_FALSE(jsonSyntaxError(R"({"a": [1, 2.5e-3, null, true], "b": {"c": "d"}})"));
  for (const char* bad : {R"({"rms": nan})", R"({"rms": inf})", R"({"rms": -nan})", R"({"track": "a"b"})",
                          R"({"track": "a\q"})", R"({"a": 1,})", R"({"a": 1} x)", ""}) {
    const auto e = jsonSyntaxError(bad);
    EXPECT_TRUE(e) << bad;
  }
  const auto e = jsonSyntaxError(R"({"rms": nan})");
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("column"), std::string::npos) << *e;
}

} // namespace gk
