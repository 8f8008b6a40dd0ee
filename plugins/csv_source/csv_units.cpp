#include "csv_units.hpp"

#include <cmath>
#include <map>

namespace kestrel::csv {

namespace {

struct Unit {
  const char* name;
  double to_si;
};

/// Dimensions, each with its units (the SI one first).
const std::map<std::string, std::vector<Unit>>& Dimensions() {
  static const std::map<std::string, std::vector<Unit>> d = {
      {"length", {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"km", 1e3}, {"ft", 0.3048}}},
      {"speed", {{"m/s", 1.0}, {"cm/s", 1e-2}, {"mm/s", 1e-3}, {"km/h", 1.0 / 3.6}}},
      {"acceleration", {{"m/s^2", 1.0}, {"g", 9.80665}, {"mg", 9.80665e-3}}},
      {"angular_rate", {{"rad/s", 1.0}, {"deg/s", M_PI / 180.0}}},
      {"angle", {{"rad", 1.0}, {"deg", M_PI / 180.0}}},
      {"one", {{"1", 1.0}}},
  };
  return d;
}

/// The dimension of each field of a type; "any" for types whose unit the
/// consuming plugin sets (scalar): every unit converts to its SI unit.
std::vector<std::string> FieldDimensions(const std::string& type) {
  if (type == "imu") return {"acceleration", "acceleration", "acceleration", "angular_rate", "angular_rate", "angular_rate"};
  if (type == "position") return {"length", "length", "length"};
  if (type == "pose") return {"length", "length", "length", "one", "one", "one", "one"};
  if (type == "velocity") return {"speed", "speed", "speed"};
  if (type == "range") return {"length"};
  if (type == "scalar") return {"any"};
  if (type == "orientation") return {"one", "one", "one", "one"};
  if (type == "orientation_euler") return {"angle", "angle", "angle"};  // csv: orientation from Euler columns
  return {};  // flag, mode: no units
}

}  // namespace

std::optional<double> UnitFactor(const std::string& type, std::size_t field, const std::string& unit,
                                 std::string* allowed) {
  const std::vector<std::string> dims = FieldDimensions(type);
  const std::string dim = field < dims.size() ? dims[field] : "one";
  allowed->clear();
  for (const auto& [name, units] : Dimensions()) {
    if (dim != "any" && name != dim) continue;
    for (const Unit& u : units) {
      if (unit == u.name) return u.to_si;
      *allowed += std::string(allowed->empty() ? "" : ", ") + u.name;
    }
  }
  return std::nullopt;
}

int StampUnitDigits(const std::string& unit) {
  if (unit == "ms") return 6;
  if (unit == "us") return 3;
  if (unit == "ns") return 0;
  return 9;
}

}  // namespace kestrel::csv
