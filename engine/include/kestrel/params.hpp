// Plugin parameters: the schema a plugin declares, and the validated values it
// receives. The engine validates every pipeline value against the schema
// before anything runs, prints the schema in `kestrel plugins`, and writes it
// into the JSON Schema of the pipeline DSL.
//
// Example (a plugin's describe function):
//
//   ParamSchema s;
//   s.Double("sigma", "m", "standard deviation of each axis").Default(0.1).Min(0, false);
//   s.Vector("lever_arm", 3, "m", "sensor position in the body frame").Default({0, 0, 0});
//   s.Enum("frame", {"world", "body"}, "frame of the measured velocity").Default("world");
//
// and, in the factory:
//
//   double sigma = params.Double("sigma");
//   Eigen::Vector3d l = params.Vector3("lever_arm");
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/error.hpp"

namespace kestrel {

enum class ParamType {
  kBool,
  kInt,
  kDouble,
  kString,
  kPath,    ///< a string resolved against the directory of the file that set it
  kVector,  ///< numbers; fixed size when ParamSpec::size > 0
  kEnum,    ///< one of ParamSpec::choices
  kStruct,  ///< a mapping with its own schema (ParamSpec::fields)
  kMap,     ///< a mapping from user-chosen names to structs of ParamSpec::fields
  kStringList,  ///< a sequence of strings (a single string is a list of one)
};

/// "bool", "int", "double", ...
const char* ParamTypeName(ParamType type);

class ParamSchema;
class Params;

/// A parameter's value, as validated. Only the member matching the type is set.
struct ParamValue {
  ParamType type = ParamType::kString;
  bool b = false;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;  ///< string, path (absolute after resolution), enum
  std::vector<double> vec;
  std::vector<std::string> list;                        ///< string list
  std::shared_ptr<Params> sub;                          ///< struct
  std::map<std::string, std::shared_ptr<Params>> map;  ///< map
  SourceLocation where;                                 ///< where the value was written

  static ParamValue Bool(bool v);
  static ParamValue Int(std::int64_t v);
  static ParamValue Double(double v);
  static ParamValue String(std::string v);
  static ParamValue Vector(std::vector<double> v);
};

/// Declaration of one parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::string unit;  ///< SI unit as written in docs, e.g. "m/s^2/sqrt(Hz)"; "" if none
  std::string doc;
  std::optional<ParamValue> default_value;  ///< absent: the parameter is required
  int size = 0;                   ///< kVector: required length (0: any length)
  bool broadcast_scalar = false;  ///< kVector: a single number fills every element
  std::optional<double> min, max; ///< numeric bounds (each element for vectors)
  bool min_inclusive = true, max_inclusive = true;
  std::vector<std::string> choices;     ///< kEnum
  std::shared_ptr<ParamSchema> fields;  ///< kStruct and kMap

  // Fluent setters for declarations.
  ParamSpec& Default(bool v);
  ParamSpec& Default(int v);
  ParamSpec& Default(double v);
  ParamSpec& Default(const char* v);
  ParamSpec& Default(const std::vector<double>& v);
  ParamSpec& Min(double v, bool inclusive = true);
  ParamSpec& Max(double v, bool inclusive = true);
  ParamSpec& Broadcast();
  /// A struct or map with no default is still optional when all its fields
  /// have defaults; Optional() makes any parameter optional without a default
  /// (Params::Has tells whether it was given).
  ParamSpec& Optional();
  bool optional = false;  ///< set by Optional()

  /// Must be given: no default, not optional, and (for a struct) some field
  /// is required. Maps may always be left out (empty).
  bool Required() const;
  /// "double", "vector[3]", "enum{world,body}", "struct", "map<struct>"
  std::string TypeString() const;
  /// The default as YAML text, or "" when there is none.
  std::string DefaultString() const;
};

/// An ordered list of parameter declarations.
class ParamSchema {
 public:
  ParamSpec& Bool(const std::string& name, const std::string& doc);
  ParamSpec& Int(const std::string& name, const std::string& unit, const std::string& doc);
  ParamSpec& Double(const std::string& name, const std::string& unit, const std::string& doc);
  ParamSpec& String(const std::string& name, const std::string& doc);
  ParamSpec& Path(const std::string& name, const std::string& doc);
  ParamSpec& Vector(const std::string& name, int size, const std::string& unit,
                    const std::string& doc);
  ParamSpec& Enum(const std::string& name, std::vector<std::string> choices,
                  const std::string& doc);
  ParamSpec& Struct(const std::string& name, ParamSchema fields, const std::string& doc);
  ParamSpec& Map(const std::string& name, ParamSchema value_fields, const std::string& doc);
  ParamSpec& StringList(const std::string& name, const std::string& doc);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* Find(const std::string& name) const;
  std::vector<std::string> Names() const;

 private:
  ParamSpec& Add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

/// Validated parameter values of one plugin instance (or one struct within).
/// Accessors throw ConfigError naming the key (programmer errors: asking for
/// an undeclared name or the wrong type).
class Params {
 public:
  Params() = default;
  Params(std::string key_path, SourceLocation where)
      : key_path_(std::move(key_path)), where_(std::move(where)) {}

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  bool Bool(const std::string& name) const;
  std::int64_t Int(const std::string& name) const;
  double Double(const std::string& name) const;
  const std::string& String(const std::string& name) const;  ///< also paths and enums
  const std::vector<std::string>& StringList(const std::string& name) const;
  Eigen::VectorXd Vector(const std::string& name) const;
  Eigen::Vector3d Vector3(const std::string& name) const;
  const Params& Struct(const std::string& name) const;
  const std::map<std::string, std::shared_ptr<Params>>& Map(const std::string& name) const;

  const ParamValue& Value(const std::string& name) const;
  /// Full key path of a parameter, e.g. "factors.lidar.sigma".
  std::string KeyPath(const std::string& name) const;
  /// Where a parameter was written (the pipeline file position, or the
  /// position of the enclosing mapping for a default).
  SourceLocation Where(const std::string& name) const;
  /// Throws a ConfigError pointing at the parameter: for checks that the
  /// schema cannot express (e.g. "min must be below max").
  [[noreturn]] void Fail(const std::string& name, const std::string& message) const;

  const std::string& key_path() const { return key_path_; }
  const SourceLocation& where() const { return where_; }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  void Set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }

 private:
  std::string key_path_;
  SourceLocation where_;
  std::map<std::string, ParamValue> values_;
};

}  // namespace kestrel
