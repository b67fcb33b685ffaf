#include "heliotrope/io/json.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <optional>

namespace heliotrope::io {
namespace {

TEST(JsonTest, KeysKeepTheirOrderAndNothingIsSpaced) {
  Json doc;
  doc["zeta"] = 1;
  doc["alpha"] = Json::array({true, false, nullptr});
  doc["mid"] = {{"b", "x"}, {"a", Json::array()}};
  EXPECT_EQ(WriteJson(doc), R"({"zeta":1,"alpha":[true,false,null],"mid":{"b":"x","a":[]}})");
}

TEST(JsonTest, NumbersAreWrittenAsJsonNumber) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Json doc = Json::array({60.0, 0.1, 1e-300, 2.220446049250313e-16, -0.0, nan,
                                std::numeric_limits<double>::infinity(), -7,
                                std::numeric_limits<std::uint64_t>::max()});
  EXPECT_EQ(WriteJson(doc),
            "[60,0.1,1e-300,2.220446049250313e-16,-0,null,null,-7,"
            "18446744073709551615]");
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, 5e-324}) {
    EXPECT_EQ(Json::parse(WriteJson(Json(x))).get<double>(), x);  // round trip
  }
}

TEST(JsonTest, StringsAreEscapedAndReadBack) {
  const std::string text = "a\"b\\c\nd\te\x01";
  EXPECT_EQ(WriteJson(Json(text)), R"("a\"b\\c\nd\te\u0001")");
  EXPECT_EQ(Json::parse(WriteJson(Json{{"k", text}}))["k"], text);
  EXPECT_EQ(WriteJson(Json("\xff")), "\"\xff\"");  // not UTF-8: passed on, not refused
}

TEST(JsonTest, AnAbsentValueIsNull) {
  EXPECT_EQ(WriteJson(ValueOrNull(std::optional<double>())), "null");
  EXPECT_EQ(WriteJson(ValueOrNull(std::optional<double>(127.4))), "127.4");
}

}  // namespace
}  // namespace heliotrope::io
