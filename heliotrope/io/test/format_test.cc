#include "heliotrope/io/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace heliotrope::io {
namespace {

TEST(FormatTest, NumbersAreShortestRoundTrip) {
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(60.0), "60");
  for (double x : {1.0 / 3.0, 67.79234570140352, 1e-300, -2.5e17}) {
    EXPECT_EQ(std::stod(JsonNumber(x)), x);
  }
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
}

TEST(FormatTest, StringsAreEscaped) { EXPECT_EQ(JsonString("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\""); }

TEST(FormatTest, NumberListsParseExactlyCountItems) {
  const auto v = ParseNumberList("0.5, 1e-3,+2,nan", 4);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ((*v)[0], 0.5);
  EXPECT_EQ((*v)[1], 1e-3);
  EXPECT_EQ((*v)[2], 2.0);
  EXPECT_TRUE(std::isnan((*v)[3]));
  EXPECT_FALSE(ParseNumberList("1,2,3", 4).has_value());
  EXPECT_FALSE(ParseNumberList("1,2,x,4", 4).has_value());
  EXPECT_FALSE(ParseNumberList("1,,3,4", 4).has_value());
  EXPECT_FALSE(ParseNumberList("", 1).has_value());
}

}  // namespace
}  // namespace heliotrope::io

namespace heliotrope::io {
namespace {

TEST(FormatTest, OneLineEscapesLineBreaks) {
  EXPECT_EQ(OneLine("a\nb\rc"), "a\\nb\\rc");
  EXPECT_EQ(OneLine("plain"), "plain");
}

}  // namespace
}  // namespace heliotrope::io

namespace heliotrope::io {
namespace {

TEST(FormatTest, ShortenCutsLongTextAndSaysHowLongItWas) {
  EXPECT_EQ(Shorten("short"), "short");
  EXPECT_EQ(Shorten(std::string(kEchoBytes, 'x')), std::string(kEchoBytes, 'x'));
  EXPECT_EQ(Shorten(std::string(10000000, 'x')),
            std::string(kEchoBytes, 'x') + "\u2026 (10000000 bytes)");
  EXPECT_EQ(Shorten("abcdef", 3), "abc\u2026 (6 bytes)");
  // A cut never splits a character: "\u00e9" is two bytes.
  EXPECT_EQ(Shorten("ab\u00e9cd", 3), "ab\u2026 (6 bytes)");
  EXPECT_EQ(Shorten("\u00e9\u00e9\u00e9", 4), "\u00e9\u00e9\u2026 (6 bytes)");
}

}  // namespace
}  // namespace heliotrope::io
