// Scenario files: protobuf text format (idl/config/scenario.proto) to the
// domain Scenario struct (simulator/scenario.h).
//
// A field the file does not set keeps the C++ struct default; repeated fields
// (obstacles, agent starts, modes) replace the default only when the file
// lists at least one element. The loader range-checks every value itself and
// reports the file position of the offending field, e.g.
//
//   deploy/config/x.pbtxt:12:5: mppi.samples: must be > 0, got -3
//   x.pbtxt:3:10: Expected ":", found "{".
//   x.pbtxt:4:3: unknown field "sampels" in sigmaplan.config.Mppi
//
// Lines and columns are 1-based. The checks are local to each field (plus the
// mode ordering and variant name); whole-scenario validation
// (ValidateScenario) is separate.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "simulator/scenario.h"

namespace sigmaplan {

/// A scenario file could not be read, parsed or has an out-of-range value.
/// what() is "source:line:column: field.path: message" (position omitted
/// where unknown).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and parses a text-format scenario file; a scenario family is
/// refused (ScenarioFile draws its instances). Throws ConfigError.
Scenario LoadScenarioFile(const std::string& path);

/// Reads and parses a robot file (scenario.proto RobotConfig): a scenario's
/// syntax with only the fields a real robot's planner, estimator and workers
/// use; any other (agents, truth_model, sensor, goal, episode_steps, ...) is
/// refused with its place. The Scenario has no people and no goal. Throws
/// ConfigError.
Scenario LoadRobotFile(const std::string& path);
Scenario ParseRobotText(const std::string& text, const std::string& source_name);

/// Parses text-format scenario `text`; `source_name` prefixes error messages
/// (normally the file name). A scenario family (crowd or random_obstacles
/// groups, services/config/scenario_family.h) becomes its instance
/// `instance_seed`, and is refused without one. Throws ConfigError.
Scenario ParseScenarioText(const std::string& text, const std::string& source_name,
                           std::optional<std::uint64_t> instance_seed = std::nullopt);

/// The text of scenario file `path`, refused when it cannot be read or sets
/// nothing (what LoadScenarioFile parses). Throws ConfigError.
std::string ReadScenarioText(const std::string& path);

}  // namespace sigmaplan
