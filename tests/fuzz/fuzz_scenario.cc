// Fuzz harness: any text as a scenario file. A bad file must end in a
// ConfigError (file:line: field: why) or, from the checks after parsing, a
// std::invalid_argument naming the field; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "services/config/scenario_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    sigmaplan::ParseScenarioText(std::string(reinterpret_cast<const char*>(data), size),
                                 "fuzz.pbtxt");
  } catch (const sigmaplan::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
