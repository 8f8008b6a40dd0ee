#include "kestrel/variable.hpp"

#include "config/validate.hpp"

namespace kestrel {

const char* VariableKindName(VariableKind kind) { return kind == VariableKind::kRotation ? "rotation" : "vector"; }

const VariableInfo& FindVariable(const Params& params, const std::string& key, const std::vector<VariableInfo>& declared,
                                 VariableKind kind, int dim) {
  const std::string name = params.String(key);
  std::vector<std::string> names;
  for (const auto& v : declared) {
    if (v.name != name) {
      names.push_back(v.name);
      continue;
    }
    const bool kind_ok = v.kind == kind, dim_ok = dim == 0 || v.dim == dim;
    if (!kind_ok || !dim_ok)
      params.Fail(key, "variable '" + name + "' is a " + VariableKindName(v.kind) +
                           (v.kind == VariableKind::kVector ? " of dim " + std::to_string(v.dim) : std::string()) +
                           "; this parameter takes a " + VariableKindName(kind) +
                           (kind == VariableKind::kVector && dim > 0 ? " of dim " + std::to_string(dim) : std::string()));
    return v;
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  params.Fail(key, "no variable named '" + name + "'" + config::DidYouMean(name, names) + "; declared under variables: " +
                       (list.empty() ? "none" : list));
}

}  // namespace kestrel
