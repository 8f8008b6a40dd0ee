// Message definitions as a ROS 2 bag stores them (MCAP schemas, encoding "ros2msg": the
// type's .msg text, then each dependency after a line of '=' and "MSG: pkg/[msg/]Name"),
// reduced to the flat list of primitive fields in CDR order, so that a bag's definition of a
// type can be compared with the one this source decodes: a same-named type with another
// layout would otherwise decode into wrong numbers without an error.
#pragma once

#include <string>
#include <vector>

namespace kestrel::rosbag2 {

/// The primitive fields of `type` in serialisation order, e.g. "int32 header.stamp.sec", from
/// a ros2msg text. Comments, blank lines, constants and default values are ignored; nested
/// types are expanded from the text's own MSG sections. Throws std::runtime_error when the
/// text does not define a type it uses (or nests more than 32 deep).
std::vector<std::string> FlatFields(const std::string& definition, const std::string& type);

/// "" when the bag's definition of `type` serialises as this build's (the same fields, in
/// the same order; fields appended after them are allowed: CDR readers ignore them), else why
/// not (the first field that differs).
std::string CompareDefinitions(const std::string& bag_definition, const std::string& type);

}  // namespace kestrel::rosbag2
