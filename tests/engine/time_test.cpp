#include "kestrel/time.hpp"

#include <gtest/gtest.h>

#include <limits>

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

TEST(Time, ParsesMillisecondsMicrosecondsAndNanosecondsExactly) {
  EXPECT_EQ(ParseDecimalTime("1432235498031.234567", 6), 1432235498031234567LL);  // ms
  EXPECT_EQ(ParseDecimalTime("1432235498031234.567", 3), 1432235498031234567LL);  // us
  EXPECT_EQ(ParseDecimalTime("1432235498031234567", 0), 1432235498031234567LL);   // ns
  EXPECT_EQ(ParseDecimalTime("-2.5", 6), -2500000LL);
  EXPECT_EQ(ParseDecimalTime("0.0015", 3), 2);  // the fourth decimal of a microsecond rounds
  EXPECT_EQ(ParseDecimalTime("2.5e3", 3), 2500000LL);
  EXPECT_EQ(ParseDecimalTime("12.5", 9), ParseSeconds("12.5"));
  // The int64 limit holds in every unit.
  EXPECT_EQ(ParseDecimalTime("9223372036854.775807", 6), std::numeric_limits<Time>::max());
  EXPECT_FALSE(ParseDecimalTime("9223372036854.775808", 6));
  EXPECT_FALSE(ParseDecimalTime("9223372036854776", 3));
  EXPECT_FALSE(ParseDecimalTime("1e19", 0));
  EXPECT_FALSE(ParseDecimalTime("1", 10));
  EXPECT_FALSE(ParseDecimalTime("ms", 6));
}

TEST(Time, RejectsGarbage) {
  EXPECT_FALSE(ParseSeconds(""));
  EXPECT_FALSE(ParseSeconds("abc"));
  EXPECT_FALSE(ParseSeconds("1.2.3"));
  EXPECT_FALSE(ParseSeconds("nan"));
  EXPECT_FALSE(ParseSeconds("inf"));
  EXPECT_FALSE(ParseNanoseconds("12.5"));
  EXPECT_FALSE(ParseNanoseconds("99999999999999999999"));
}

// Issue 12: near the int64 limit, ParseSeconds computed whole * 1e9 + frac in int64 and
// overflowed (UBSan: signed integer overflow in time.cpp) instead of refusing the text.
TEST(Time, ParsesSecondsUpToTheInt64LimitAndRefusesBeyond) {
  constexpr Time kMax = std::numeric_limits<Time>::max(), kMin = std::numeric_limits<Time>::min();
  EXPECT_EQ(ParseSeconds("9223372036.854775807"), kMax);
  EXPECT_EQ(ParseSeconds("+9223372036.854775807"), kMax);
  EXPECT_EQ(ParseSeconds("9223372036.8547758064"), kMax - 1);
  EXPECT_EQ(ParseSeconds("-9223372036.854775808"), kMin);
  EXPECT_EQ(ParseSeconds("-9223372036.854775807"), kMin + 1);
  EXPECT_EQ(ParseSeconds("-9223372036.8547758075"), kMin);  // rounds to the minimum
  EXPECT_EQ(ParseSeconds("0009223372036"), 9223372036 * kNanosPerSecond);
  for (const char* text : {"9223372036.854775808", "9223372036.999999999", "9223372036.8547758075",
                           "-9223372036.854775809", "-9223372036.999999999", "9223372037", "-9223372037",
                           "99999999999999999999.5", "9223372036854775807"}) {
    EXPECT_FALSE(ParseSeconds(text)) << text;
  }
}

TEST(Time, ParsesNanosecondsUpToTheInt64Limit) {
  EXPECT_EQ(ParseNanoseconds("9223372036854775807"), std::numeric_limits<Time>::max());
  EXPECT_EQ(ParseNanoseconds("-9223372036854775808"), std::numeric_limits<Time>::min());
  EXPECT_EQ(ParseNanoseconds("-0"), 0);
  EXPECT_FALSE(ParseNanoseconds("9223372036854775808"));
  EXPECT_FALSE(ParseNanoseconds("-9223372036854775809"));
  EXPECT_FALSE(ParseNanoseconds("-"));
}

TEST(Time, FormatsNineDecimals) {
  EXPECT_EQ(FormatSeconds(1432235498031234567LL), "1432235498.031234567");
  EXPECT_EQ(FormatSeconds(-1500000000LL), "-1.500000000");
  EXPECT_EQ(*ParseSeconds(FormatSeconds(123456789012345LL)), 123456789012345LL);
}

}  // namespace kestrel
