// Fuzz target: the experiment file (LoadExperiment: variants, seeds, the
// scenario and the pipelines it names, their overrides), written as
// experiment.yaml in the work folder; "#--- scenario" starts a scenario
// file written beside it as scenario.yaml.
#include <string>

#include "experiment/experiment_config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kestrel;
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string scenario;
  if (const std::size_t at = text.find("\n#--- scenario\n"); at != std::string::npos) {
    scenario = text.substr(at + 15);
    text.resize(at);
  }
  fuzz::WriteFile("scenario.yaml", scenario);
  const std::string file = fuzz::WriteFile("experiment.yaml", text);
  fuzz::ExpectOnlyKestrelErrors([&] { LoadExperiment(file); });
  return 0;
}
