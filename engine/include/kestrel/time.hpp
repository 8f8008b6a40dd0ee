// Time in Kestrel: signed 64-bit integer nanoseconds since an arbitrary epoch
// (the data's own clock). Doubles are never used to store a stamp; they appear
// only for durations handed to numeric code (seconds).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kestrel {

/// A stamp or a duration in nanoseconds.
using Time = std::int64_t;

constexpr Time kNanosPerSecond = 1'000'000'000;

/// Duration in seconds, for numeric code. Exact for |t| < 2^53 ns (104 days).
inline double ToSeconds(Time t) { return static_cast<double>(t) * 1e-9; }

/// Nearest nanosecond to a duration in seconds.
Time FromSeconds(double seconds);

/// Parses a decimal number of seconds ("12.000000123", "-3", "1e-3") into
/// nanoseconds without going through a double when the text is a plain
/// decimal, so stamps such as 1432235498.031234567 keep every digit.
/// Digits past the ninth decimal round to the nearest nanosecond. Returns
/// nullopt when the text is not a finite number (or overflows int64 ns).
std::optional<Time> ParseSeconds(std::string_view text);

/// Parses an integer number of nanoseconds.
std::optional<Time> ParseNanoseconds(std::string_view text);

/// Parses a decimal number of units of 10^unit_digits nanoseconds (9:
/// seconds, as ParseSeconds; 6: milliseconds; 3: microseconds; 0:
/// nanoseconds, rounded) into nanoseconds, exactly for plain decimals.
/// nullopt when not a finite number, past int64 ns, or unit_digits outside 0..9.
std::optional<Time> ParseDecimalTime(std::string_view text, int unit_digits);

/// "12.345678901" (seconds with nine decimals).
std::string FormatSeconds(Time t);

}  // namespace kestrel
