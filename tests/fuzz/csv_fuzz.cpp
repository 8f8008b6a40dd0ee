// Fuzz target: the CSV data source. Input: a first line with the topic's
// settings (a YAML flow mapping, e.g. "{type: imu}" or "{type: range,
// id_column: anchor}"), then the bytes of the CSV file. Every row is read.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kestrel;
  const auto parts = fuzz::SplitFirstLine(data, size);
  const std::string settings(parts.first);
  fuzz::WriteFile("data.csv", parts.second);
  fuzz::ExpectOnlyKestrelErrors([&] {
    fuzz::ReadAllFromSource("csv", "source: csv\ndir: " + fuzz::WorkDir() + "\ntopics:\n  /fuzz: " +
                                       settings + "\n");
  });
  fuzz::ExpectOnlyKestrelErrors([&] {  // the same file as a second topic's, with its own settings replaced
    fuzz::ReadAllFromSource("csv", "source: csv\ndir: " + fuzz::WorkDir() +
                                       "\ntopics:\n  /imu: {file: data.csv, type: imu}\n  /range: {file: data.csv, "
                                       "type: range, id_column: anchor}\n");
  });
  return 0;
}
