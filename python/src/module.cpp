// _kestrel: the compiled half of `import kestrel` (the package in ../kestrel
// wraps it). It calls the engine's own code paths: io/pipeline_run.hpp (what
// `kestrel validate` and `kestrel run` do) and experiment/experiment_runner.hpp
// (`kestrel experiment`).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "errors.hpp"
#include "experiment_binding.hpp"
#include "pipeline_binding.hpp"
#include "plugins/plugin_registry.hpp"
#include "util/find_program.hpp"

#ifndef KESTREL_VERSION
#define KESTREL_VERSION "unknown"
#endif

namespace py = pybind11;

PYBIND11_MODULE(_kestrel, m) {
  m.doc() = "Kestrel's engine (use the kestrel package, not this module)";
  m.attr("__version__") = KESTREL_VERSION;
  kestrel::python::RegisterErrorTranslation();
  kestrel::python::RegisterPipeline(m);
  kestrel::python::RegisterExperiment(m);
  m.def("plugin_search_path", [] { return kestrel::PluginRegistry::SearchPath({}); },
        "The folders searched for plugins (KESTREL_PLUGIN_PATH, then the bundled folder).");
  m.def("engine_library", &kestrel::EngineLibraryPath, "The engine library (libkestrel.so) in use.");
  m.def("kestrel_command", &kestrel::KestrelCommand, "The kestrel command beside the engine (experiments run it).");
}
