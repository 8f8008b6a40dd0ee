// The pipeline's `variables:` section (docs/pipeline.md 5a): unknowns beyond
// the navigation states, each with its kind, initial value, optional prior and
// whether it is held fixed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "kestrel/error.hpp"
#include "kestrel/params.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

struct VariableDecl {
  VariableInfo info;            ///< name, kind, dim, fixed (id set when the graph has it)
  std::vector<double> initial;  ///< ambient values: a vector's dim, a rotation's quaternion x y z w
  struct Prior {
    std::vector<double> mean;   ///< ambient, as `initial`
    std::vector<double> sigma;  ///< per tangent axis (a rotation's in rad)
  };
  std::optional<Prior> prior;
  SourceLocation where;
};

/// The schema of one entry (for validation and `kestrel schema`).
ParamSchema VariableSchema();

/// Parses `variables:` (nullptr or null: none); every error goes to `sink`.
std::vector<VariableDecl> ParseVariables(const config::Node* node, DiagnosticSink& sink);

/// A variable that the factor instance `instance` declares for itself
/// (FactorSetup::DeclareVariable), named "<instance>.<name>"; a PluginError
/// naming the instance when the request is not valid.
VariableDecl VariableFromRequest(const VariableRequest& request, const std::string& instance);

}  // namespace kestrel
