// Scenario families: a scenario file with crowd (Agents.crowd) or random
// obstacle (World.random_obstacles) groups, from which a seed draws one
// concrete instance (idl/config/scenario.proto, docs/CONFIGURATION.md
// "Scenario families").
//
// The draw is a function of the file and the seed alone, the same on every
// machine: a std::mt19937_64 (whose output the standard fixes) seeded with
// the seed, mapped to integers and doubles here rather than by the
// standard library's distributions (whose algorithms it leaves open).
// Groups are drawn in file order, the obstacle groups first (the people
// keep clear of them). An instance is an ordinary scenario: the groups are
// replaced by the obstacles and people drawn, listed after the file's own.
#pragma once

#include <google/protobuf/text_format.h>

#include <cstdint>
#include <optional>
#include <string>

#include "idl/config/scenario.pb.h"
#include "simulator/scenario.h"

namespace sigmaplan {

/// Most people of an instance, the file's and the drawn together (the
/// tracker's largest batch, predictor/agent_tracker.h).
inline constexpr int kMaxFamilyPeople = kMaxTrackedAgents;
/// Most obstacles of an instance, the file's and the drawn together.
inline constexpr int kMaxFamilyObstacles = 10000;
/// Draws of one person's start or one obstacle's centre before the group is
/// given up as impossible (too many, too close, or too small a region).
inline constexpr int kPlacementTries = 10000;

/// Whether the scenario has at least one crowd or random_obstacles group.
bool IsScenarioFamily(const config::Scenario& m);

/// Instance `seed` of `family` (IsScenarioFamily): every group checked and
/// replaced by what it draws. `tree` (may be null) is the parse info of the
/// text `family` came from, for the positions of the errors. Without a seed
/// the family is refused: a tool or process that has none (the DDS
/// pipeline) runs only instances. Throws ConfigError
/// ("source:line:column: field.path: message").
config::Scenario DrawScenarioInstance(const config::Scenario& family,
                                      const google::protobuf::TextFormat::ParseInfoTree* tree,
                                      const std::string& source_name,
                                      std::optional<std::uint64_t> seed);

/// A scenario file read once: an ordinary scenario or a family, whose
/// instances the tools (sigmaplan-episode, sigmaplan-eval) draw per seed.
class ScenarioFile {
 public:
  /// Reads and parses `path` (ReadScenarioText); the values, a family's
  /// groups included, are checked by Load. Throws ConfigError.
  explicit ScenarioFile(std::string path);

  const std::string& path() const { return path_; }
  bool is_family() const { return family_; }
  /// The family's name: the file's `name`, else the file name without its folder and extension.
  const std::string& family_name() const { return family_name_; }

  /// The scenario of `seed`: a family's instance `seed`, an ordinary file's
  /// scenario whatever the seed. Throws ConfigError.
  Scenario Load(std::uint64_t seed) const;
  /// Instance `seed` of a family as the text of an ordinary scenario file
  /// (a comment naming family and seed, then the text format; a relative
  /// world.map made absolute, so that the file loads from any folder): it
  /// loads to the same scenario as Load(seed). Throws ConfigError, and
  /// std::logic_error for an ordinary file.
  std::string InstanceText(std::uint64_t seed) const;
  /// "family NAME, seed S" for the tools' summaries.
  std::string InstanceLabel(std::uint64_t seed) const;

 private:
  std::string path_;
  std::string text_;
  bool family_{false};
  std::string family_name_;
};

}  // namespace sigmaplan
