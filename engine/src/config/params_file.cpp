// kestrel/params_file.hpp: a YAML file of a program's own, through the same
// machinery as pipelines (extends, --set, Validate, diagnostics).
#include "kestrel/params_file.hpp"

#include <filesystem>
#include <sstream>

#include "config/config_node.hpp"
#include "config/validate.hpp"

namespace kestrel {

Params LoadParamsFile(const std::string& path, const ParamSchema& schema,
                      const std::vector<std::string>& overrides, const std::set<std::string>& reserved) {
  config::Node tree;
  if (path.empty()) {
    tree = config::Node::Map(SourceLocation{"<command line>"});
  } else {
    if (!std::filesystem::exists(path)) throw ConfigError(SourceLocation{path}, "", "file not found");
    tree = config::LoadWithExtends(path);
  }
  DiagnosticSink sink;
  config::ApplyOverrides(tree, overrides, sink);
  Params params = config::Validate(tree, schema, "", sink, reserved);
  sink.ThrowIfAny();
  return params;
}

namespace {

void MarkdownRows(const ParamSchema& schema, const std::string& prefix, std::ostream& os) {
  for (const auto& s : schema.specs()) {
    std::string range;
    if (s.min) range += (s.min_inclusive ? ">= " : "> ") + config::ShortNumber(*s.min);
    if (s.max)
      range += std::string(range.empty() ? "" : ", ") + (s.max_inclusive ? "<= " : "< ") +
               config::ShortNumber(*s.max);
    std::string def = s.default_value ? "`" + s.DefaultString() + "`" : (s.Required() ? "required" : "optional");
    os << "| `" << prefix << s.name << "` | " << s.TypeString() << " | " << (s.unit.empty() ? "" : s.unit)
       << " | " << def << " | " << range << " | " << s.doc << " |\n";
    if (s.fields)
      MarkdownRows(*s.fields, prefix + s.name + (s.type == ParamType::kMap ? ".<name>." : "."), os);
  }
}

}  // namespace

std::string ParamsMarkdown(const ParamSchema& schema) {
  std::ostringstream os;
  os << "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
  MarkdownRows(schema, "", os);
  return os.str();
}

}  // namespace kestrel
