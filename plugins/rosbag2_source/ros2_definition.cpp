#include "ros2_definition.hpp"

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ros2_messages.hpp"
#include "ros_conversions.hpp"

namespace kestrel::rosbag2 {

namespace {

constexpr int kMaxDepth = 32;
constexpr std::size_t kMaxFields = 100000;

const std::set<std::string>& Primitives() {
  static const std::set<std::string> p = {"bool",   "byte",   "char",   "int8",    "uint8",   "int16",  "uint16",
                                          "int32",  "uint32", "int64",  "uint64",  "float32", "float64", "string",
                                          "wstring"};
  return p;
}

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

/// "pkg/msg/Name" and "pkg/Name" -> "pkg/Name".
std::string Normal(const std::string& type) { return ros_common::Ros1TypeName(type); }

struct Parsed {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> fields;  ///< type -> (type, name)
};

Parsed Parse(const std::string& text, const std::string& main_type) {
  Parsed p;
  std::string current = Normal(main_type);
  std::istringstream in(text);
  std::string line;
  p.fields[current];
  while (std::getline(in, line)) {
    const std::string t = Trim(line);
    if (t.size() >= 3 && t.find_first_not_of('=') == std::string::npos) continue;  // a separator
    if (t.rfind("MSG:", 0) == 0) {
      current = Normal(Trim(t.substr(4)));
      p.fields[current];
      continue;
    }
    const std::string code = Trim(t.substr(0, t.find('#')));
    if (code.empty()) continue;
    std::istringstream words(code);
    std::string type, name;
    words >> type >> name;
    if (name.empty() || name.find('=') != std::string::npos || code.find('=') != std::string::npos)
      continue;  // a constant ("int8 STATUS_FIX = 0", "uint8 ULTRASOUND=0") or not a field
    p.fields[current].push_back({type, name});
  }
  return p;
}

void Flatten(const Parsed& p, const std::string& type, const std::string& prefix, int depth,
             std::vector<std::string>* out) {
  if (depth > kMaxDepth) throw std::runtime_error("the definition nests more than 32 types deep");
  auto it = p.fields.find(type);
  if (it == p.fields.end()) throw std::runtime_error("the definition does not define " + type);
  const std::string package = type.substr(0, type.find('/'));
  for (const auto& [field_type, name] : it->second) {
    if (out->size() > kMaxFields) throw std::runtime_error("the definition has too many fields");
    const auto bracket = field_type.find('[');
    std::string base = field_type.substr(0, bracket);
    const std::string array = bracket == std::string::npos ? "" : field_type.substr(bracket);
    const auto bound = base.find("<=");  // bounded strings: string<=10
    if (bound != std::string::npos) base = base.substr(0, bound);
    if (Primitives().count(base)) {
      out->push_back(base + array + " " + prefix + name);
      continue;
    }
    std::string nested = base.find('/') != std::string::npos ? Normal(base) : base == "Header" ? "std_msgs/Header"
                                                                                                : package + "/" + base;
    if (!array.empty()) {  // an array of messages: its element fields, marked with the array
      std::vector<std::string> inner;
      Flatten(p, nested, "", depth + 1, &inner);
      for (const auto& f : inner) out->push_back(array + " " + prefix + name + "." + f);
      continue;
    }
    Flatten(p, nested, prefix + name + ".", depth + 1, out);
  }
}

}  // namespace

std::vector<std::string> FlatFields(const std::string& definition, const std::string& type) {
  std::vector<std::string> out;
  Flatten(Parse(definition, type), Normal(type), "", 0, &out);
  return out;
}

std::string CompareDefinitions(const std::string& bag_definition, const std::string& type) {
  const std::string mine = msg::Definition(type);
  if (mine.empty() || bag_definition.empty()) return "";
  std::vector<std::string> ours, theirs;
  ours = FlatFields(mine, type);
  try {
    theirs = FlatFields(bag_definition, type);
  } catch (const std::runtime_error& e) {
    return std::string("its stored definition does not parse (") + e.what() + ")";
  }
  for (std::size_t k = 0; k < ours.size(); ++k) {
    if (k >= theirs.size())
      return "its stored definition ends after " + std::to_string(k) + " fields, before '" + ours[k] +
             "' of the ROS 2 standard this source decodes";
    // Field names may differ in spelling only where the layout does not: compare the types.
    const std::string a = ours[k].substr(0, ours[k].find(' ')), b = theirs[k].substr(0, theirs[k].find(' '));
    if (a != b)
      return "its stored definition has '" + theirs[k] + "' where the ROS 2 standard this source decodes has '" +
             ours[k] + "' (field " + std::to_string(k) + "): a different message layout";
  }
  return "";
}

}  // namespace kestrel::rosbag2
