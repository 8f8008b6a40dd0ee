// The engine's exceptions as Python exceptions (kestrel/errors.py): Error,
// ConfigError (with its diagnostics), DataError, PluginError; the messages
// are the engine's, the ones `kestrel` prints.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace kestrel::python {

/// A Python str of engine text, undecodable bytes as \xNN escapes (messages quote files).
pybind11::str Text(const std::string& s);

/// Registers the translator of kestrel::Error and its subclasses.
void RegisterErrorTranslation();

}  // namespace kestrel::python
