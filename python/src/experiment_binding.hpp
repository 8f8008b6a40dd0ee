// _kestrel.run_experiment: the engine's experiment runner
// (experiment/experiment_runner.hpp, what `kestrel experiment` runs), for
// kestrel/experiment.py.
#pragma once

#include <pybind11/pybind11.h>

namespace kestrel::python {

void RegisterExperiment(pybind11::module_& m);

}  // namespace kestrel::python
