#include "reader_loader.hpp"

#include <boost/dll/runtime_symbol_info.hpp>

#include "kestrel/error.hpp"

namespace kestrel::mat_source {

DeferredMatSource::DeferredMatSource(const SourceSetup& setup) {
  const boost::dll::fs::path path = boost::dll::this_line_location().parent_path() / "mat.d" / "mat_reader.so";
  boost::dll::fs::error_code ec;
  if (!boost::dll::fs::exists(path, ec))
    throw PluginError("plugin 'mat': its .mat reader " + path.string() +
                      " is missing (the plugin and its mat.d/ folder are installed together)");
  reader_.load(path, ec);
  if (ec)
    throw PluginError("plugin 'mat': its .mat reader " + path.string() + " cannot be loaded (" + ec.message() +
                      "); reinstall Kestrel with libmatio (libmatio11)");
  if (!reader_.has("kestrel_mat_reader_open"))
    throw PluginError("plugin 'mat': " + path.string() + " has no kestrel_mat_reader_open");
  auto open = reader_.get<DataSource*(const SourceSetup&)>("kestrel_mat_reader_open");
  source_.reset(open(setup));
}

DeferredMatSource::~DeferredMatSource() { source_.reset(); }

}  // namespace kestrel::mat_source
