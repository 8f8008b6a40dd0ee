#include "kestrel/time.hpp"

#include <gtest/gtest.h>

namespace kestrel {

TEST(Time, ParsesDecimalSecondsExactly) {
  EXPECT_EQ(ParseSeconds("1432235498.031234567"), 1432235498031234567LL);
  EXPECT_EQ(ParseSeconds("0.000000001"), 1);
  EXPECT_EQ(ParseSeconds("12"), 12 * kNanosPerSecond);
  EXPECT_EQ(ParseSeconds("-1.5"), -1500000000LL);
  EXPECT_EQ(ParseSeconds("100.0050"), 100005000000LL);
  EXPECT_EQ(ParseSeconds(".5"), 500000000LL);
}

TEST(Time, RoundsTheTenthDecimal) {
  EXPECT_EQ(ParseSeconds("0.0000000015"), 2);
  EXPECT_EQ(ParseSeconds("0.0000000014"), 1);
}

TEST(Time, ParsesScientificNotation) { EXPECT_EQ(ParseSeconds("1e-3"), 1000000); }

TEST(Time, RejectsGarbage) {
  EXPECT_FALSE(ParseSeconds(""));
  EXPECT_FALSE(ParseSeconds("abc"));
  EXPECT_FALSE(ParseSeconds("1.2.3"));
  EXPECT_FALSE(ParseSeconds("nan"));
  EXPECT_FALSE(ParseSeconds("inf"));
  EXPECT_FALSE(ParseNanoseconds("12.5"));
  EXPECT_FALSE(ParseNanoseconds("99999999999999999999"));
}

TEST(Time, FormatsNineDecimals) {
  EXPECT_EQ(FormatSeconds(1432235498031234567LL), "1432235498.031234567");
  EXPECT_EQ(FormatSeconds(-1500000000LL), "-1.500000000");
  EXPECT_EQ(*ParseSeconds(FormatSeconds(123456789012345LL)), 123456789012345LL);
}

}  // namespace kestrel
