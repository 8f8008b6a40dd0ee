// Data source "mat": named variables of a MATLAB .mat file as topics
// (docs/plugins/mat.md). Each topic's variable holds one sample per row (or per
// column) and the time variable one stamp per sample.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "kestrel/data_source.hpp"

namespace kestrel::mat_source {

class MatSource final : public DataSource {
 public:
  explicit MatSource(const SourceSetup& setup);
  ~MatSource() override;
  std::vector<TopicInfo> Topics() const override { return topics_; }
  std::optional<Measurement> Next() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<TopicInfo> topics_;
};

}  // namespace kestrel::mat_source
