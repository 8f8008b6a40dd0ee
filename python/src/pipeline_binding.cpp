#include "pipeline_binding.hpp"

#include "errors.hpp"

#include <pybind11/stl.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/pipeline_run.hpp"
#include "trajectory_arrays.hpp"

namespace py = pybind11;

namespace kestrel::python {
namespace {

/// What a run leaves for Python, copied out of the session while the GIL is released.
struct BodyStates {
  std::string name;
  std::vector<RecordedState> final_states;
  bool has_realtime = false;
  std::vector<RecordedState> realtime_states;
};

/// Run messages to logging.getLogger("kestrel") (info, warning, error).
RunLog PythonLog(bool quiet) {
  RunLog log;
  log.progress = !quiet;
  log.write = [](RunLog::Level level, const std::string& message) {
    py::gil_scoped_acquire gil;
    try {
      py::object logger = py::module_::import("logging").attr("getLogger")("kestrel");
      const char* method = level == RunLog::kError ? "error" : level == RunLog::kWarning ? "warning" : "info";
      logger.attr(method)(Text(message));
    } catch (py::error_already_set& e) {
      // A handler or filter that raises must not abort the run half-way (its outputs are
      // committed or abandoned by the engine, not by a log line): reported as unraisable.
      e.discard_as_unraisable("kestrel: a logging handler raised while a run was writing a message");
    }
  };
  return log;
}

class PyPipeline {
 public:
  PyPipeline(const std::string& file, const std::vector<std::string>& overrides, bool check_data)
      : loaded_(std::make_unique<LoadedPipeline>(LoadPipeline(file, overrides))) {
    if (check_data) Validate();
  }

  void Validate() const {
    py::gil_scoped_release nogil;  // the data source may read its files
    CheckPipelineData(loaded_->pipeline);
  }

  const Pipeline& p() const { return loaded_->pipeline; }

  std::vector<std::string> Bodies() const {
    std::vector<std::string> names;
    for (const auto& b : p().bodies) names.push_back(b.name);
    return names;
  }

  py::dict Factors() const {
    py::dict d;
    for (const auto& f : p().factors)
      d[py::str(f.name)] = py::dict(py::arg("plugin") = f.plugin ? f.plugin->d().name : std::string(),
                                    py::arg("topic") = f.topic, py::arg("bodies") = f.bodies,
                                    py::arg("enabled") = f.enabled);
    return d;
  }

  std::vector<std::pair<std::string, std::string>> Plugins() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const LoadedPlugin* lp : loaded_->registry->All()) out.emplace_back(lp->d().name, lp->file);
    return out;
  }

  py::dict Run(const std::string& output_dir, bool quiet) const {
    PipelineRunOptions o;
    o.output_dir = output_dir;
    o.log = PythonLog(quiet);
    o.keep_states = true;
    std::vector<BodyStates> bodies;
    o.inspect = [&bodies](const Session& s) {
      for (int b = 0; b < s.graph().NumBodies(); ++b) {
        BodyStates bs;
        bs.name = s.graph().body(b).name;
        if (const TrajectoryRecorder* f = s.archive().FinalOf(b)) bs.final_states = f->states();
        if (const TrajectoryRecorder* r = s.archive().RealtimeOf(b)) {
          bs.has_realtime = true;
          bs.realtime_states = r->states();
        }
        bodies.push_back(std::move(bs));
      }
    };
    PipelineRunResult r;
    {
      py::gil_scoped_release nogil;  // a run takes seconds to hours; other Python threads go on
      r = RunPipeline(loaded_->pipeline, o);
    }
    py::dict out;
    out["output_dir"] = r.output_dir;
    out["files"] = r.files;
    out["summary_json"] = r.summary_json;
    out["status"] = r.status;
    out["warnings"] = r.warnings;
    py::dict trajectories;
    for (const auto& b : bodies) {
      py::dict d;
      d["final"] = TrajectoryArrays(b.final_states);
      d["realtime"] = b.has_realtime ? py::object(TrajectoryArrays(b.realtime_states)) : py::none();
      trajectories[py::str(b.name)] = d;
    }
    out["trajectories"] = trajectories;
    return out;
  }

 private:
  std::unique_ptr<LoadedPipeline> loaded_;
};

}  // namespace

void RegisterPipeline(py::module_& m) {
  py::class_<PyPipeline>(m, "Pipeline", "A loaded and validated pipeline (use kestrel.load_pipeline).")
      .def(py::init<const std::string&, const std::vector<std::string>&, bool>(), py::arg("file"),
           py::arg("overrides"), py::arg("check_data") = true)
      .def("validate", &PyPipeline::Validate, "Session::Prepare: the data against the factors and plugins.")
      .def("run", &PyPipeline::Run, py::arg("output_dir") = "", py::arg("quiet") = false,
           "Runs into output_dir (\"\": outputs.dir); a dict of raw results (kestrel.Result wraps it).")
      .def_property_readonly("file", [](const PyPipeline& p) { return p.p().file; })
      .def_property_readonly("name", [](const PyPipeline& p) { return p.p().name; })
      .def_property_readonly("output_dir", [](const PyPipeline& p) { return p.p().output_dir; })
      .def_property_readonly("estimator", [](const PyPipeline& p) { return p.p().estimator.String("type"); })
      .def_property_readonly("bodies", &PyPipeline::Bodies)
      .def_property_readonly("factors", &PyPipeline::Factors)
      .def_property_readonly("plugins", &PyPipeline::Plugins)
      .def_property_readonly("resolved_yaml", [](const PyPipeline& p) { return config::ToYaml(p.p().tree); });
}

}  // namespace kestrel::python
