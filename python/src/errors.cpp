#include "errors.hpp"

#include "kestrel/error.hpp"

namespace py = pybind11;

namespace kestrel::python {

py::str Text(const std::string& s) {
  // Engine messages quote file contents and paths, which need not be UTF-8: never a
  // UnicodeDecodeError in place of the engine's error.
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace");
  if (!o) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

namespace {

// The classes live in the pure-Python part (kestrel/errors.py), so that they
// have docstrings, pickle and subclass like any Python exception.
void Raise(const char* type, const std::string& message, py::object diagnostics = py::none()) {
  py::object errors = py::module_::import("kestrel.errors");
  py::object cls = errors.attr(type);
  py::object text = Text(message);
  py::object exc = diagnostics.is_none() ? cls(text) : cls(text, diagnostics);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

py::list Diagnostics(const ConfigError& e) {
  py::object make = py::module_::import("kestrel.errors").attr("Diagnostic");
  py::list out;
  for (const Diagnostic& d : e.diagnostics())
    out.append(make(Text(d.where.file), d.where.line, d.where.column, Text(d.key_path), Text(d.message)));
  return out;
}

}  // namespace

void RegisterErrorTranslation() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      Raise("ConfigError", e.what(), Diagnostics(e));
    } catch (const DataError& e) {
      Raise("DataError", e.what());
    } catch (const PluginError& e) {
      Raise("PluginError", e.what());
    } catch (const Error& e) {
      Raise("Error", e.what());
    }
  });
}

}  // namespace kestrel::python
