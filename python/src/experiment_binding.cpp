#include "experiment_binding.hpp"

#include <pybind11/stl.h>

#include "experiment/experiment_runner.hpp"

namespace py = pybind11;

namespace kestrel::python {

void RegisterExperiment(py::module_& m) {
  m.def(
      "run_experiment",
      [](const std::string& file, const std::string& output_dir, long seeds, int jobs, bool quiet,
         const std::string& backend, const std::string& partition, int max_parallel, int runs_per_task) {
        ExperimentOptions o;
        o.file = file;
        o.output_dir = output_dir;
        o.seeds = seeds;
        o.parallel = jobs;
        o.quiet = quiet;
        o.backend = backend;
        o.partition = partition;
        o.max_parallel = max_parallel;
        o.runs_per_task = runs_per_task;
        ExperimentResult r;
        {
          // The runs are child processes (kestrel run); this thread waits for
          // them, and must be the one that started them (PR_SET_PDEATHSIG).
          py::gil_scoped_release nogil;
          r = RunExperiment(o);
        }
        py::dict out;
        out["output_dir"] = r.output_dir;
        out["variants"] = r.variants;
        out["seeds"] = r.seeds;
        out["csv"] = r.csv;
        out["paired"] = r.paired;
        out["rms_markdown"] = r.rms_markdown;
        out["figures_note"] = r.figures_note;
        out["timing_note"] = r.timing_note;
        out["failures"] = r.failures;
        return out;
      },
      py::arg("file"), py::arg("output_dir") = "", py::arg("seeds") = 0, py::arg("jobs") = 0,
      py::arg("quiet") = false, py::arg("backend") = "", py::arg("partition") = "", py::arg("max_parallel") = 0,
      py::arg("runs_per_task") = 0, "Runs an experiment file; a dict of raw results (kestrel.ExperimentResult wraps it).");
}

}  // namespace kestrel::python
