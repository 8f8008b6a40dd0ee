#include "pipeline/json_schema.hpp"

#include "pipeline/pipeline.hpp"

namespace kestrel {
using nlohmann::json;

namespace {

json Describe(const ParamSpec& s) {
  std::string d = s.doc;
  if (!s.unit.empty()) d += " [" + s.unit + "]";
  return d;
}

json NumberBounds(json j, const ParamSpec& s) {
  if (s.min) j[s.min_inclusive ? "minimum" : "exclusiveMinimum"] = *s.min;
  if (s.max) j[s.max_inclusive ? "maximum" : "exclusiveMaximum"] = *s.max;
  return j;
}

json SpecSchema(const ParamSpec& s, bool strict) {
  json j;
  switch (s.type) {
    case ParamType::kBool: j = {{"type", "boolean"}}; break;
    case ParamType::kInt: j = NumberBounds({{"type", "integer"}}, s); break;
    case ParamType::kDouble: j = NumberBounds({{"type", "number"}}, s); break;
    case ParamType::kString:
    case ParamType::kPath: j = {{"type", "string"}}; break;
    case ParamType::kEnum: j = {{"enum", s.choices}}; break;
    case ParamType::kStringList:
      j = {{"anyOf", json::array({{{"type", "string"}}, {{"type", "array"}, {"items", {{"type", "string"}}}}})}};
      break;
    case ParamType::kVector: {
      json arr = {{"type", "array"}, {"items", NumberBounds({{"type", "number"}}, s)}};
      if (s.size > 0) {
        arr["minItems"] = s.size;
        arr["maxItems"] = s.size;
      }
      j = s.broadcast_scalar ? json{{"anyOf", json::array({NumberBounds({{"type", "number"}}, s), arr})}} : arr;
      break;
    }
    case ParamType::kStruct: j = ParamsJsonSchema(*s.fields, strict); break;
    case ParamType::kMap:
      j = {{"type", "object"}, {"additionalProperties", ParamsJsonSchema(*s.fields, strict)}};
      break;
  }
  j["description"] = Describe(s);
  if (s.default_value) {
    const ParamValue& v = *s.default_value;
    switch (v.type) {
      case ParamType::kBool: j["default"] = v.b; break;
      case ParamType::kInt: j["default"] = v.i; break;
      case ParamType::kDouble: j["default"] = v.d; break;
      case ParamType::kVector: j["default"] = v.vec; break;
      case ParamType::kStringList: j["default"] = v.list; break;
      default: j["default"] = v.s;
    }
  }
  return j;
}

/// Properties and required names of a schema, to merge into another object.
void AddProperties(const ParamSchema& schema, bool strict, json* props, json* required) {
  for (const auto& s : schema.specs()) {
    (*props)[s.name] = SpecSchema(s, strict);
    if (strict && s.Required() && s.type != ParamType::kStruct && s.type != ParamType::kMap)
      required->push_back(s.name);
  }
}

/// A section that names a plugin by `key`: the engine's keys, then for each
/// plugin of the role an if/then with that plugin's parameters.
json PluginSectionSchema(const PluginRegistry& registry, PluginRole role, const std::string& key,
                         const json& engine_props, bool strict) {
  json names = json::array();
  json all_of = json::array();
  for (const LoadedPlugin* p : registry.All()) {
    if (p->d().role != role) continue;
    names.push_back(p->d().name);
    json props = json::object(), required = json::array();
    AddProperties(p->d().schema, strict, &props, &required);
    json then = {{"properties", props}};
    if (!required.empty()) then["required"] = required;
    all_of.push_back({{"if", {{"properties", {{key, {{"const", p->d().name}}}}}, {"required", {key}}}},
                      {"then", then}});
  }
  json props = engine_props;
  props[key] = {{"enum", names}, {"description", std::string(PluginRoleName(role)) + " plugin"}};
  json j = {{"type", "object"}, {"properties", props}, {"unevaluatedProperties", false}};
  if (!all_of.empty()) j["allOf"] = all_of;
  if (strict) j["required"] = json::array({key});
  return j;
}

json Root(const PluginRegistry& registry, bool strict) {
  json string_or_list = {{"anyOf", json::array({{{"type", "string"}}, {{"type", "array"}, {"items", {{"type", "string"}}}}})}};
  json robust = ParamsJsonSchema(RobustSchema(), strict);
  json gate = ParamsJsonSchema(GateSchema(), strict);
  json factor_engine = {
      {"topic", {{"type", "string"}, {"description", "topic the instance consumes"}}},
      {"body", {{"type", "string"}, {"description", "the body it acts on"}}},
      {"between", {{"type", "array"}, {"items", {{"type", "string"}}}, {"minItems", 2}, {"maxItems", 2},
                   {"description", "the two bodies it acts between"}}},
      {"enabled", {{"type", "boolean"}, {"default", true}}},
      {"robust", robust},
      {"gate", gate},
      {"association", {{"enum", {"exact", "nearest"}}, {"default", "exact"}}},
      {"sensor_frame", {{"type", "string"}, {"description", "the frame the measurements are in (frames:)"}}}};
  json motion_engine = {{"topic", {{"type", "string"}, {"description", "the motion model's topic"}}},
                        {"sensor_frame", {{"type", "string"}, {"description", "the frame the IMU is in (frames:)"}}}};
  json body = {
      {"type", "object"},
      {"additionalProperties", false},
      {"properties",
       {{"frame", {{"type", "string"}, {"description", "the body frame's name (default: the body's name)"}}},
        {"kind", {{"enum", {"nav", "position"}}, {"default", "nav"}}},
        {"motion", PluginSectionSchema(registry, PluginRole::kMotionModel, "plugin", motion_engine, strict)},
        {"states", ParamsJsonSchema(StatesSchema(), strict)},
        {"truth", {{"type", "string"}, {"description", "truth topic (type pose or position)"}}},
        {"truth_alignment", {{"enum", {"none", "se3", "sim3", "posyaw"}}, {"default", "none"}}},
        {"initial", ParamsJsonSchema(InitialSchema(), strict)},
        {"prior", ParamsJsonSchema(PriorSchema(), strict)}}}};
  json root = {
      {"type", "object"},
      {"additionalProperties", false},
      {"properties",
       {{"kestrel", {{"const", kPipelineDslVersion}, {"description", "DSL version"}}},
        {"name", {{"type", "string"}}},
        {"description", {{"type", "string"}}},
        {"extends", string_or_list},
        {"plugin_paths", string_or_list},
        {"data", PluginSectionSchema(registry, PluginRole::kDataSource, "source", json::object(), strict)},
        {"frame", {{"enum", {"enu", "ned"}}, {"default", "enu"}}},
        {"streams", {{"type", "object"},
                     {"additionalProperties",
                      PluginSectionSchema(registry, PluginRole::kStreamProcessor, "plugin",
                                          json{{"input", {{"type", "string"}, {"description", "the topic the stream reads"}}},
                                               {"reference", {{"type", "string"},
                                                              {"description", "a flag topic the stream's flags are "
                                                                              "compared with (precision, recall)"}}}},
                                          strict)}}},
        {"frames", {{"type", "object"}, {"additionalProperties", ParamsJsonSchema(FrameTree::EntrySchema(), strict)}}},
        {"variables", {{"type", "object"}, {"additionalProperties", ParamsJsonSchema(VariableSchema(), strict)}}},
        {"bodies", {{"type", "object"}, {"additionalProperties", body}}},
        {"estimator", ParamsJsonSchema(EstimatorSchema(), strict)},
        {"factors", {{"type", "object"},
                     {"additionalProperties",
                      PluginSectionSchema(registry, PluginRole::kFactor, "plugin", factor_engine, strict)}}},
        {"outputs", ParamsJsonSchema(OutputsSchema(), strict)}}}};
  if (strict) root["required"] = json::array({"kestrel", "name", "data", "bodies"});
  return root;
}

/// A null value means "not given" (defaults apply; in an extends overlay it
/// removes the key): every property accepts null. In the partial variant
/// (files with extends:) a plugin section may carry parameters without
/// repeating `plugin:`, so unknown keys cannot be told from parameters there;
/// and any key may be null there, since a null removes a key the base file set
/// (e.g. `dir: null` when an overlay switches the data source from csv to rosbag).
void Relax(json& j, bool partial) {
  if (j.is_object()) {
    if (partial) j.erase("unevaluatedProperties");
    if (partial && j.contains("additionalProperties") && j["additionalProperties"] == false)
      j["additionalProperties"] = {{"type", "null"}};
    for (auto& [key, value] : j.items()) Relax(value, partial);
    if (j.contains("properties") && j["properties"].is_object())
      for (auto& [name, sub] : j["properties"].items()) sub = json{{"anyOf", json::array({sub, {{"type", "null"}}})}};
  } else if (j.is_array()) {
    for (auto& v : j) Relax(v, partial);
  }
}

}  // namespace

json ParamsJsonSchema(const ParamSchema& schema, bool strict) {
  json props = json::object(), required = json::array();
  AddProperties(schema, strict, &props, &required);
  json j = {{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
  if (!required.empty()) j["required"] = required;
  return j;
}

json PipelineJsonSchema(const PluginRegistry& registry) {
  json j;
  j["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  j["$id"] = "https://kestrel.invalid/pipeline-v1.schema.json";
  j["title"] = "Kestrel pipeline (DSL v1)";
  json strict = Root(registry, true), partial = Root(registry, false);
  Relax(strict, false);
  Relax(partial, true);
  j["$defs"] = {{"pipeline", strict}, {"partial", partial}};
  j["if"] = {{"required", {"extends"}}};
  j["then"] = {{"$ref", "#/$defs/partial"}};
  j["else"] = {{"$ref", "#/$defs/pipeline"}};
  return j;
}

}  // namespace kestrel
