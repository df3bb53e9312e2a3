// Command-line handling shared by the sigmaplan tools (sigmaplan-episode,
// sigmaplan-eval): a small strict flag parser, strict number parsing, and the
// error convention (one line on stderr, "see --help", exit status 2).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/params.h"
#include "services/config/scenario_family.h"
#include "simulator/scenario.h"

namespace sigmaplan::tools {

/// Exit status for bad input (usage, flags, scenario file).
inline constexpr int kExitUsage = 2;
/// Exit status for a failure while running (I/O, plot script).
inline constexpr int kExitFailure = 1;

/// Bad command-line input. what() is one line, without the program name.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One flag of a tool. `value_name` empty: a switch (no value).
struct FlagSpec {
  std::string name;          ///< without the leading "--"
  std::string value_name;    ///< e.g. "FILE"; empty for a switch
  std::string help;          ///< one line
  std::string default_text;  ///< shown in --help; empty: none
  bool required{false};
};

/// What Parse found: flag name -> value ("" for a switch).
class ParsedFlags {
 public:
  bool help() const { return help_; }
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  /// The value of a flag given on the command line, else `fallback`.
  std::string Get(const std::string& name, const std::string& fallback = "") const;

 private:
  friend class FlagParser;
  bool help_{false};
  std::map<std::string, std::string> values_;
};

/// Accepts "--name value", "--name=value" and switches "--name"; "--help" and
/// "-h" anywhere request help (then nothing else is checked). Everything else
/// is a UsageError: an unknown flag, a missing value, a flag given twice, a
/// value for a switch, a positional argument, a missing required flag.
class FlagParser {
 public:
  FlagParser(std::string program, std::string description, std::vector<std::string> examples);

  void Add(FlagSpec spec);
  ParsedFlags Parse(int argc, const char* const* argv) const;
  ParsedFlags Parse(const std::vector<std::string>& args) const;  ///< args without argv[0]
  /// Full --help text: usage line, description, flags with defaults, examples.
  std::string Usage() const;
  const std::string& program() const { return program_; }

 private:
  const FlagSpec* Find(const std::string& name) const;

  std::string program_;
  std::string description_;
  std::vector<std::string> examples_;
  std::vector<FlagSpec> flags_;
};

// Strict number parsing: the whole text must be a number in range (no
// leading '+' or spaces, no trailing characters). `flag` names the flag in
// the UsageError message.
std::int64_t ParseInt(const std::string& text, const std::string& flag, std::int64_t min,
                      std::int64_t max);
std::uint64_t ParseUint64(const std::string& text, const std::string& flag);

/// One prediction variant name (planner/params.h). UsageError naming it.
PredictionConfig ParseVariant(const std::string& name, const std::string& flag);
/// A comma-separated list of variants, in the order given; no empty items, no
/// duplicates (after normalisation, e.g. "mc-020" == "mc-20").
std::vector<PredictionConfig> ParseVariantList(const std::string& text, const std::string& flag);

/// file.Load(seed) (a family's instance `seed`) + ValidateScenario. Throws
/// ConfigError (message with file:line:column) or UsageError (whole-scenario
/// validation, "FILE: ..." or "FILE (family NAME, seed S): ...").
Scenario LoadValidScenario(const ScenarioFile& file, std::uint64_t seed);

/// The command line as one shell-quoted string (for reports).
std::string JoinCommandLine(int argc, const char* const* argv);
/// Quotes `word` for a POSIX shell when it needs it.
std::string ShellQuote(const std::string& word);

/// `message` on one line: newlines become "; ".
std::string OneLine(const std::string& message);

/// Runs `body` and maps exceptions to the tools' error convention:
/// UsageError and ConfigError print "PROGRAM: error: MESSAGE (see --help)" and
/// return kExitUsage; any other exception prints "PROGRAM: error: MESSAGE" and
/// returns kExitFailure (MESSAGE passed through OneLine). Otherwise returns
/// what `body` returns.
int RunTool(const std::string& program, const std::function<int()>& body);

}  // namespace sigmaplan::tools
