#include "reader_loader.hpp"

#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <mutex>

#include "kestrel/error.hpp"

namespace kestrel::mat_source {

namespace {

using OpenFn = DataSource* (*)(const SourceSetup&);

/// The reader's entry point, loading the library on the first call. The handle
/// is kept for the life of the process (see reader_loader.hpp); a failure is
/// not remembered, so a later call tries again.
OpenFn ReaderEntryPoint() {
  static std::mutex mutex;
  static OpenFn open = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (open) return open;
  const boost::dll::fs::path path = boost::dll::this_line_location().parent_path() / "mat.d" / "mat_reader.so";
  boost::dll::fs::error_code ec;
  if (!boost::dll::fs::exists(path, ec))
    throw PluginError("plugin 'mat': its .mat reader " + path.string() +
                      " is missing (the plugin and its mat.d/ folder are installed together)");
  void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw PluginError("plugin 'mat': its .mat reader " + path.string() + " cannot be loaded (" +
                      (why ? why : "unknown reason") + "); reinstall Kestrel with libmatio (libmatio11)");
  }
  void* symbol = dlsym(handle, "kestrel_mat_reader_open");
  if (!symbol) {
    dlclose(handle);  // nothing of it was used
    throw PluginError("plugin 'mat': " + path.string() + " has no kestrel_mat_reader_open");
  }
  open = reinterpret_cast<OpenFn>(symbol);
  return open;
}

}  // namespace

DeferredMatSource::DeferredMatSource(const SourceSetup& setup) : source_(ReaderEntryPoint()(setup)) {}

}  // namespace kestrel::mat_source
