#include "kestrel/params.hpp"

#include <sstream>

namespace kestrel {

const char* ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kPath: return "path";
    case ParamType::kVector: return "vector";
    case ParamType::kEnum: return "enum";
    case ParamType::kStruct: return "struct";
    case ParamType::kMap: return "map";
    case ParamType::kStringList: return "string list";
  }
  return "?";
}

ParamValue ParamValue::Bool(bool v) {
  ParamValue p;
  p.type = ParamType::kBool;
  p.b = v;
  return p;
}
ParamValue ParamValue::Int(std::int64_t v) {
  ParamValue p;
  p.type = ParamType::kInt;
  p.i = v;
  p.d = static_cast<double>(v);
  return p;
}
ParamValue ParamValue::Double(double v) {
  ParamValue p;
  p.type = ParamType::kDouble;
  p.d = v;
  return p;
}
ParamValue ParamValue::String(std::string v) {
  ParamValue p;
  p.type = ParamType::kString;
  p.s = std::move(v);
  return p;
}
ParamValue ParamValue::Vector(std::vector<double> v) {
  ParamValue p;
  p.type = ParamType::kVector;
  p.vec = std::move(v);
  return p;
}

ParamSpec& ParamSpec::Default(bool v) {
  default_value = ParamValue::Bool(v);
  return *this;
}
ParamSpec& ParamSpec::Default(int v) {
  if (type == ParamType::kDouble || type == ParamType::kVector) return Default(static_cast<double>(v));
  default_value = ParamValue::Int(v);
  return *this;
}

bool ParamSpec::Required() const {
  if (default_value || optional) return false;
  if (type == ParamType::kMap) return false;
  if (type == ParamType::kStruct) {
    for (const auto& f : fields->specs())
      if (f.Required()) return true;
    return false;
  }
  return true;
}
ParamSpec& ParamSpec::Default(double v) {
  default_value = ParamValue::Double(v);
  if (type == ParamType::kVector)
    default_value = ParamValue::Vector(std::vector<double>(size > 0 ? size : 1, v));
  return *this;
}
ParamSpec& ParamSpec::Default(const char* v) {
  default_value = ParamValue::String(v);
  default_value->type = type;
  if (type == ParamType::kStringList) default_value->list = {v};
  return *this;
}
ParamSpec& ParamSpec::Default(const std::vector<double>& v) {
  default_value = ParamValue::Vector(v);
  return *this;
}
ParamSpec& ParamSpec::Min(double v, bool inclusive) {
  min = v;
  min_inclusive = inclusive;
  return *this;
}
ParamSpec& ParamSpec::Max(double v, bool inclusive) {
  max = v;
  max_inclusive = inclusive;
  return *this;
}
ParamSpec& ParamSpec::Broadcast() {
  broadcast_scalar = true;
  return *this;
}
ParamSpec& ParamSpec::Optional() {
  optional = true;
  return *this;
}

std::string ParamSpec::TypeString() const {
  switch (type) {
    case ParamType::kVector:
      return size > 0 ? "vector[" + std::to_string(size) + "]" + (broadcast_scalar ? " or number" : "")
                      : "vector";
    case ParamType::kEnum: {
      std::string s = "enum{";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? "," : "") + choices[i];
      return s + "}";
    }
    case ParamType::kMap: return "map<name, struct>";
    default: return ParamTypeName(type);
  }
}

std::string ParamSpec::DefaultString() const {
  if (!default_value) return "";
  const ParamValue& v = *default_value;
  std::ostringstream os;
  switch (v.type) {
    case ParamType::kBool: return v.b ? "true" : "false";
    case ParamType::kInt: return std::to_string(v.i);
    case ParamType::kDouble: os << v.d; return os.str();
    case ParamType::kVector:
      os << "[";
      for (std::size_t i = 0; i < v.vec.size(); ++i) os << (i ? ", " : "") << v.vec[i];
      os << "]";
      return os.str();
    case ParamType::kStringList: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.list.size(); ++i) s += (i ? ", " : "") + v.list[i];
      return s + "]";
    }
    default: return v.s;
  }
}

ParamSpec& ParamSchema::Add(ParamSpec spec) {
  for (auto& s : specs_)
    if (s.name == spec.name) {
      s = std::move(spec);
      return s;
    }
  specs_.push_back(std::move(spec));
  return specs_.back();
}

namespace {
ParamSpec Make(const std::string& name, ParamType type, const std::string& unit,
               const std::string& doc) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.unit = unit;
  s.doc = doc;
  return s;
}
}  // namespace

ParamSpec& ParamSchema::Bool(const std::string& n, const std::string& doc) {
  return Add(Make(n, ParamType::kBool, "", doc));
}
ParamSpec& ParamSchema::Int(const std::string& n, const std::string& unit, const std::string& doc) {
  return Add(Make(n, ParamType::kInt, unit, doc));
}
ParamSpec& ParamSchema::Double(const std::string& n, const std::string& unit,
                               const std::string& doc) {
  return Add(Make(n, ParamType::kDouble, unit, doc));
}
ParamSpec& ParamSchema::String(const std::string& n, const std::string& doc) {
  return Add(Make(n, ParamType::kString, "", doc));
}
ParamSpec& ParamSchema::Path(const std::string& n, const std::string& doc) {
  return Add(Make(n, ParamType::kPath, "", doc));
}
ParamSpec& ParamSchema::StringList(const std::string& n, const std::string& doc) {
  return Add(Make(n, ParamType::kStringList, "", doc));
}
ParamSpec& ParamSchema::Vector(const std::string& n, int size, const std::string& unit,
                               const std::string& doc) {
  ParamSpec s = Make(n, ParamType::kVector, unit, doc);
  s.size = size;
  return Add(std::move(s));
}
ParamSpec& ParamSchema::Enum(const std::string& n, std::vector<std::string> choices,
                             const std::string& doc) {
  ParamSpec s = Make(n, ParamType::kEnum, "", doc);
  s.choices = std::move(choices);
  return Add(std::move(s));
}
ParamSpec& ParamSchema::Struct(const std::string& n, ParamSchema fields, const std::string& doc) {
  ParamSpec s = Make(n, ParamType::kStruct, "", doc);
  s.fields = std::make_shared<ParamSchema>(std::move(fields));
  return Add(std::move(s));
}
ParamSpec& ParamSchema::Map(const std::string& n, ParamSchema fields, const std::string& doc) {
  ParamSpec s = Make(n, ParamType::kMap, "", doc);
  s.fields = std::make_shared<ParamSchema>(std::move(fields));
  return Add(std::move(s));
}

const ParamSpec* ParamSchema::Find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> ParamSchema::Names() const {
  std::vector<std::string> n;
  for (const auto& s : specs_) n.push_back(s.name);
  return n;
}

// ---- Params ----

const ParamValue& Params::Value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw ConfigError(where_, KeyPath(name),
                      "parameter was not given and has no default (plugin asked for an "
                      "undeclared or optional parameter)");
  return it->second;
}

namespace {
[[noreturn]] void WrongType(const Params& p, const std::string& name, const char* wanted) {
  p.Fail(name, std::string("plugin asked for a ") + wanted + " but the parameter is a " +
                   ParamTypeName(p.Value(name).type));
}
}  // namespace

bool Params::Bool(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kBool) WrongType(*this, name, "bool");
  return v.b;
}
std::int64_t Params::Int(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kInt) WrongType(*this, name, "int");
  return v.i;
}
double Params::Double(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type == ParamType::kInt) return static_cast<double>(v.i);
  if (v.type != ParamType::kDouble) WrongType(*this, name, "double");
  return v.d;
}
const std::string& Params::String(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kString && v.type != ParamType::kPath && v.type != ParamType::kEnum)
    WrongType(*this, name, "string");
  return v.s;
}
const std::vector<std::string>& Params::StringList(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kStringList) WrongType(*this, name, "string list");
  return v.list;
}
Eigen::VectorXd Params::Vector(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kVector) WrongType(*this, name, "vector");
  return Eigen::Map<const Eigen::VectorXd>(v.vec.data(), static_cast<Eigen::Index>(v.vec.size()));
}
Eigen::Vector3d Params::Vector3(const std::string& name) const {
  Eigen::VectorXd v = Vector(name);
  if (v.size() != 3) Fail(name, "expected 3 numbers, found " + std::to_string(v.size()));
  return v;
}
const Params& Params::Struct(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kStruct || !v.sub) WrongType(*this, name, "struct");
  return *v.sub;
}
const std::map<std::string, std::shared_ptr<Params>>& Params::Map(const std::string& name) const {
  const auto& v = Value(name);
  if (v.type != ParamType::kMap) WrongType(*this, name, "map");
  return v.map;
}

std::string Params::KeyPath(const std::string& name) const {
  return key_path_.empty() ? name : key_path_ + "." + name;
}

SourceLocation Params::Where(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end() && it->second.where.Known()) return it->second.where;
  return where_;
}

void Params::Fail(const std::string& name, const std::string& message) const {
  throw ConfigError(Where(name), KeyPath(name), message);
}

}  // namespace kestrel
