// The JSON Schema (draft 2020-12) of the pipeline DSL, including the
// parameters of every plugin found, for editors (YAML language servers) and
// for checking pipelines with any JSON Schema validator.
//
// A file with `extends:` may be partial (its base provides the rest), so such
// files are checked against a variant with no required keys.
#pragma once

#include <nlohmann/json.hpp>

#include "plugins/plugin_registry.hpp"

namespace kestrel {

nlohmann::json PipelineJsonSchema(const PluginRegistry& registry);

/// One ParamSchema as a JSON Schema object (strict: with "required").
nlohmann::json ParamsJsonSchema(const ParamSchema& schema, bool strict);

}  // namespace kestrel
