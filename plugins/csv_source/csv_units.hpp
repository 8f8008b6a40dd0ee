// Units of CSV value columns: what `units:` may name for each measurement
// type's fields, and the factor that turns a value into the SI unit the
// engine's types use (docs/pipeline.md section 12).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace kestrel::csv {

/// The SI factor of `unit` for field `field` (0-based) of measurement type
/// `type`, or nullopt with `*allowed` set to the units that field takes.
std::optional<double> UnitFactor(const std::string& type, std::size_t field, const std::string& unit,
                                 std::string* allowed);

/// A stamp unit (s, ms, us, ns) as the number of decimal digits of
/// nanoseconds in it (9, 6, 3, 0).
int StampUnitDigits(const std::string& unit);

}  // namespace kestrel::csv
