// _kestrel.Pipeline: a loaded, validated pipeline (io/pipeline_run.hpp) and
// its runs, for kestrel/pipeline.py.
#pragma once

#include <pybind11/pybind11.h>

namespace kestrel::python {

void RegisterPipeline(pybind11::module_& m);

}  // namespace kestrel::python
