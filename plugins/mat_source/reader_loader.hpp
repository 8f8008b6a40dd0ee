// The "mat" plugin's data source as the engine sees it: a thin forwarder that
// loads the reader library (mat.d/mat_reader.so beside the plugin, which links
// libmatio) when a pipeline opens a .mat file. libmatio brings HDF5 and, through
// it, curl, GnuTLS, Kerberos and LDAP: about 40 libraries and 20 ms that every
// `kestrel` command paid at start-up when the plugin linked them itself, though
// few pipelines read .mat files (docs/performance.md, section 4).
//
// The reader is loaded once per process and never unloaded, like the plugins
// themselves (plugin_registry.cpp): HDF5 registers per-thread destructors in
// its own code, so unloading it would crash every thread that had read a v7.3
// file when that thread ends.
#pragma once

#include <memory>

#include "kestrel/data_source.hpp"

namespace kestrel::mat_source {

class DeferredMatSource final : public DataSource {
 public:
  /// Loads the reader (the first time) and opens the file; a reader that
  /// cannot be loaded is a PluginError naming its path and the loader's reason.
  explicit DeferredMatSource(const SourceSetup& setup);
  std::vector<TopicInfo> Topics() const override { return source_->Topics(); }
  std::optional<Measurement> Next() override { return source_->Next(); }
  std::map<std::string, std::map<std::string, long>> Dropped() const override { return source_->Dropped(); }

 private:
  std::unique_ptr<DataSource> source_;
};

}  // namespace kestrel::mat_source
