// Data source "csv": one CSV file per topic, merged in time order.
#pragma once

#include <memory>
#include <vector>

#include "csv_topic_reader.hpp"
#include "kestrel/data_source.hpp"

namespace kestrel::csv {

class CsvSource final : public DataSource {
 public:
  explicit CsvSource(const SourceSetup& setup);
  std::vector<TopicInfo> Topics() const override { return topics_; }
  std::optional<Measurement> Next() override;
  std::map<std::string, std::map<std::string, long>> Dropped() const override;

 private:
  std::vector<TopicInfo> topics_;
  std::vector<std::unique_ptr<TopicReader>> readers_;
  std::vector<std::optional<Measurement>> heads_;  ///< one look-ahead per reader
};

}  // namespace kestrel::csv
