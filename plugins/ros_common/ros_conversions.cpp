#include "ros_conversions.hpp"

namespace kestrel::ros_common {

std::string Ros1TypeName(const std::string& ros_type) {
  const auto a = ros_type.find('/');
  if (a == std::string::npos) return ros_type;
  const auto b = ros_type.find('/', a + 1);
  if (b == std::string::npos || ros_type.compare(a + 1, b - a - 1, "msg") != 0) return ros_type;
  return ros_type.substr(0, a) + ros_type.substr(b);
}

std::string Ros2TypeName(const std::string& ros_type) {
  const auto a = ros_type.find('/');
  if (a == std::string::npos || ros_type.find('/', a + 1) != std::string::npos) return ros_type;
  return ros_type.substr(0, a) + "/msg" + ros_type.substr(a);
}

const ConversionInfo* FindConversion(const std::vector<const ConversionInfo*>& table, const std::string& ros_type,
                                     const std::string& kestrel_type, const std::string& field) {
  for (const auto* c : table)
    if (c->ros_type == ros_type && c->kestrel_type == kestrel_type && (field.empty() || c->field == field)) return c;
  return nullptr;
}

std::vector<std::string> ProducibleTypes(const std::vector<const ConversionInfo*>& table, const std::string& ros_type) {
  std::vector<std::string> out;
  for (const auto* c : table)
    if (c->ros_type == ros_type && (out.empty() || out.back() != c->kestrel_type)) out.push_back(c->kestrel_type);
  return out;
}

std::vector<std::string> FieldsFor(const std::vector<const ConversionInfo*>& table, const std::string& ros_type,
                                   const std::string& kestrel_type) {
  std::vector<std::string> out;
  for (const auto* c : table)
    if (c->ros_type == ros_type && c->kestrel_type == kestrel_type) out.push_back(c->field);
  return out;
}

std::vector<std::string> SupportedRosTypes(const std::vector<const ConversionInfo*>& table, bool ros2) {
  std::vector<std::string> out;
  for (const auto* c : table) {
    const std::string name = ros2 ? Ros2TypeName(c->ros_type) : c->ros_type;
    if (out.empty() || out.back() != name) out.push_back(name);
  }
  return out;
}

std::string ConversionTableMarkdown(const std::vector<const ConversionInfo*>& table, bool ros2) {
  std::string s =
      "| ROS type | Kestrel type | field (`field:`) | stamp | covariance | frame |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto* c : table) {
    s += "| `" + (ros2 ? Ros2TypeName(c->ros_type) : c->ros_type) + "` | `" + c->kestrel_type + "` | `" + c->field +
         "` | " + (c->has_header ? "header or receive" : "receive") + " | " +
         (c->covariance.empty() ? "none" : c->covariance) + " | " + c->note + " |\n";
  }
  return s;
}

}  // namespace kestrel::ros_common
