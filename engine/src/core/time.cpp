#include "kestrel/time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace kestrel {

Time FromSeconds(double seconds) { return static_cast<Time>(std::llround(seconds * 1e9)); }

namespace {

// Parsing accumulates the magnitude in uint64 and checks it against the largest
// magnitude of the sign (2^63 - 1, or 2^63 for a negative value) before any
// arithmetic could leave that range, so text near or past the int64 limit is
// refused (nullopt), never signed overflow.
constexpr std::uint64_t kMaxPositive = static_cast<std::uint64_t>(std::numeric_limits<Time>::max());
constexpr std::uint64_t kNanos = static_cast<std::uint64_t>(kNanosPerSecond);

std::uint64_t MaxMagnitude(bool negative) { return negative ? kMaxPositive + 1 : kMaxPositive; }

/// magnitude <= MaxMagnitude(negative).
Time WithSign(std::uint64_t magnitude, bool negative) {
  if (!negative) return static_cast<Time>(magnitude);
  if (magnitude == 0) return 0;
  return -static_cast<Time>(magnitude - 1) - 1;  // -2^63 without negating 2^63
}

}  // namespace

std::optional<Time> ParseNanoseconds(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::size_t i = 0;
  bool negative = false;
  if (text[0] == '-' || text[0] == '+') {
    negative = text[0] == '-';
    i = 1;
  }
  if (i == text.size()) return std::nullopt;
  const std::uint64_t limit = MaxMagnitude(negative);
  std::uint64_t value = 0;
  for (; i < text.size(); ++i) {
    char c = text[i];
    if (c < '0' || c > '9') return std::nullopt;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (value > (limit - d) / 10) return std::nullopt;
    value = value * 10 + d;
  }
  return WithSign(value, negative);
}

std::optional<Time> ParseDecimalTime(std::string_view text, int unit_digits) {
  if (text.empty() || unit_digits < 0 || unit_digits > 9) return std::nullopt;
  std::uint64_t unit = 1;  // nanoseconds per unit: 10^unit_digits
  for (int k = 0; k < unit_digits; ++k) unit *= 10;
  // Plain decimal: [sign] digits [. digits] -> exact integer arithmetic.
  std::size_t i = 0;
  bool negative = false;
  if (text[0] == '-' || text[0] == '+') {
    negative = text[0] == '-';
    i = 1;
  }
  bool plain = i < text.size();
  bool seen_digit = false, seen_dot = false;
  for (std::size_t k = i; k < text.size(); ++k) {
    char c = text[k];
    if (c >= '0' && c <= '9') {
      seen_digit = true;
    } else if (c == '.' && !seen_dot) {
      seen_dot = true;
    } else {
      plain = false;
      break;
    }
  }
  if (plain && seen_digit) {
    const std::uint64_t limit = MaxMagnitude(negative);
    std::uint64_t whole = 0, frac = 0;
    int frac_digits = 0;
    bool after_dot = false;
    bool round_up = false;
    for (std::size_t k = i; k < text.size(); ++k) {
      char c = text[k];
      if (c == '.') {
        after_dot = true;
        continue;
      }
      const auto d = static_cast<std::uint64_t>(c - '0');
      if (!after_dot) {
        // whole * 10 + d <= limit / unit (for seconds the same 9223372036 s for both signs)
        if (whole > (limit / unit - d) / 10) return std::nullopt;
        whole = whole * 10 + d;
      } else if (frac_digits < unit_digits) {
        frac = frac * 10 + d;
        ++frac_digits;
      } else if (frac_digits == unit_digits) {
        round_up = d >= 5;
        ++frac_digits;
      }
    }
    for (int k = std::min(frac_digits, unit_digits); k < unit_digits; ++k) frac *= 10;
    const std::uint64_t whole_ns = whole * unit;  // <= limit: checked above
    const std::uint64_t rest = frac + (round_up ? 1 : 0);  // <= unit
    if (rest > limit - whole_ns) return std::nullopt;  // e.g. 9223372036.854775808 s
    return WithSign(whole_ns + rest, negative);
  }
  // Scientific notation and the like: through strtod.
  std::string copy(text);
  char* end = nullptr;
  double v = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || !std::isfinite(v)) return std::nullopt;
  const double ns = v * static_cast<double>(unit);
  if (std::abs(ns) > 9.2e18) return std::nullopt;
  return static_cast<Time>(std::llround(ns));
}

std::optional<Time> ParseSeconds(std::string_view text) { return ParseDecimalTime(text, 9); }

std::string FormatSeconds(Time t) {
  char buf[48];
  const char* sign = t < 0 ? "-" : "";
  unsigned long long a = t < 0 ? static_cast<unsigned long long>(-(t + 1)) + 1
                               : static_cast<unsigned long long>(t);
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", sign, a / 1000000000ULL, a % 1000000000ULL);
  return buf;
}

}  // namespace kestrel
