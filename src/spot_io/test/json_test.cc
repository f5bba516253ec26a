#include "spot_io/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace spot_io {
namespace {

std::string JsonErrorOf(const std::string& text) {
  try {
    (void)ParseJson(text, "f.json");
  } catch (const IoError& e) {
    return e.what();
  }
  return "<no IoError>";
}

TEST(Json, ParsesAndLocatesErrors) {
  EXPECT_EQ(ParseJson("{\"a\": [1, 2]}", "f.json")["a"][1], 2);
  const std::string e = JsonErrorOf("{\"a\": 1,\n \"b\": }");
  EXPECT_NE(e.find("f.json: invalid JSON at line 2, column 7"), std::string::npos) << e;
  EXPECT_NE(JsonErrorOf("").find("f.json: invalid JSON at line 1"), std::string::npos);
  EXPECT_NE(JsonErrorOf("[1e400]").find("invalid JSON"), std::string::npos);
  EXPECT_NE(JsonErrorOf("[NaN]").find("invalid JSON"), std::string::npos);
  EXPECT_NE(JsonErrorOf("{\"a\": \"\xff\"}").find("invalid JSON"), std::string::npos);
}

// Deeply nested input is parsed and destroyed without recursion (nlohmann 3.11).
TEST(Json, DeepNestingDoesNotOverflowTheStack) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  EXPECT_NO_THROW((void)ParseJson(deep, "deep.json"));
  EXPECT_NE(JsonErrorOf(std::string(200000, '[')).find("invalid JSON"), std::string::npos);
}

TEST(Json, WritesNonFiniteAsNull) {
  const std::string p = ::testing::TempDir() + "/spot_io_json_test.json";
  WriteJsonFile(p, {{"x", std::numeric_limits<double>::infinity()}, {"s", "a\"b"}});
  EXPECT_EQ(ReadFile(p, "json"), "{\n  \"s\": \"a\\\"b\",\n  \"x\": null\n}\n");
  WriteJsonFile(p, {{"bad", std::string("\xff")}});  // invalid UTF-8 is replaced, not thrown
  EXPECT_NO_THROW((void)ReadJsonFile(p, "json"));
}

}  // namespace
}  // namespace spot_io
