#include "services/tools/cli.h"

#include <algorithm>
#include <charconv>
#include <exception>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "services/config/scenario_config.h"

namespace sigmaplan::tools {
namespace {

std::string Dashed(const std::string& name) { return "--" + name; }

enum class NumberParse { kOk, kNotANumber, kOutOfRange };

template <typename T>
NumberParse ParseWhole(const std::string& text, T* out) {
  if (text.empty()) return NumberParse::kNotANumber;
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  if (ptr != last || ec == std::errc::invalid_argument) return NumberParse::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberParse::kOutOfRange;
  return ec == std::errc() ? NumberParse::kOk : NumberParse::kNotANumber;
}

}  // namespace

std::string ParsedFlags::Get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

FlagParser::FlagParser(std::string program, std::string description,
                       std::vector<std::string> examples)
    : program_(std::move(program)),
      description_(std::move(description)),
      examples_(std::move(examples)) {}

void FlagParser::Add(FlagSpec spec) { flags_.push_back(std::move(spec)); }

const FlagSpec* FlagParser::Find(const std::string& name) const {
  for (const FlagSpec& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

ParsedFlags FlagParser::Parse(int argc, const char* const* argv) const {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return Parse(args);
}

ParsedFlags FlagParser::Parse(const std::vector<std::string>& args) const {
  ParsedFlags parsed;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      parsed.help_ = true;
      return parsed;
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) {
      if (!arg.empty() && arg[0] == '-') throw UsageError("unknown flag '" + arg + "'");
      throw UsageError("unexpected argument '" + arg + "'");
    }
    std::string name = arg.substr(2);
    std::string value;
    bool inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name.resize(eq);
      inline_value = true;
    }
    const FlagSpec* spec = Find(name);
    if (spec == nullptr) throw UsageError("unknown flag '" + Dashed(name) + "'");
    if (parsed.Has(name)) throw UsageError("flag '" + Dashed(name) + "' given twice");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError("flag '" + Dashed(name) + "' takes no value");
    } else if (!inline_value) {
      // A following "--flag" is a forgotten value, not the value.
      if (i + 1 >= args.size() || args[i + 1].compare(0, 2, "--") == 0) {
        throw UsageError("flag '" + Dashed(name) + "' needs a value (" + spec->value_name + ")");
      }
      value = args[++i];
    }
    if (!spec->value_name.empty() && value.empty()) {
      throw UsageError("flag '" + Dashed(name) + "' needs a non-empty value (" + spec->value_name +
                       ")");
    }
    parsed.values_[name] = value;
  }
  for (const FlagSpec& f : flags_) {
    if (f.required && !parsed.Has(f.name)) {
      throw UsageError("missing required flag '" + Dashed(f.name) + "'");
    }
  }
  return parsed;
}

std::string FlagParser::Usage() const {
  std::ostringstream os;
  os << "usage: " << program_;
  for (const FlagSpec& f : flags_) {
    std::string item = Dashed(f.name);
    if (!f.value_name.empty()) item += " " + f.value_name;
    os << " " << (f.required ? item : "[" + item + "]");
  }
  os << "\n\n" << description_ << "\n\nflags:\n";
  std::size_t width = 0;
  std::vector<std::string> left;
  for (const FlagSpec& f : flags_) {
    left.push_back(Dashed(f.name) + (f.value_name.empty() ? "" : " " + f.value_name));
    width = std::max(width, left.back().size());
  }
  left.emplace_back("--help, -h");
  width = std::max(width, left.back().size());
  for (std::size_t i = 0; i < flags_.size(); ++i) {
    const FlagSpec& f = flags_[i];
    os << "  " << left[i] << std::string(width - left[i].size() + 2, ' ') << f.help;
    if (f.required) {
      os << " (required)";
    } else if (!f.default_text.empty()) {
      os << " (default: " << f.default_text << ")";
    }
    os << "\n";
  }
  os << "  " << left.back() << std::string(width - left.back().size() + 2, ' ')
     << "print this help and exit\n";
  if (!examples_.empty()) {
    os << "\nexample" << (examples_.size() > 1 ? "s" : "") << ":\n";
    for (const std::string& e : examples_) os << "  " << e << "\n";
  }
  os << "\nexit status: 0 on success, " << kExitUsage << " for bad input (flags, scenario file), "
     << kExitFailure << " for a failure while running.\n";
  return os.str();
}

std::int64_t ParseInt(const std::string& text, const std::string& flag, std::int64_t min,
                      std::int64_t max) {
  std::int64_t v = 0;
  const NumberParse result = ParseWhole(text, &v);
  if (result == NumberParse::kNotANumber) {
    throw UsageError(flag + ": not an integer: '" + text + "'");
  }
  if (result == NumberParse::kOutOfRange || v < min || v > max) {
    std::ostringstream os;
    os << flag << ": must be in [" << min << ", " << max << "], got " << text;
    throw UsageError(os.str());
  }
  return v;
}

std::uint64_t ParseUint64(const std::string& text, const std::string& flag) {
  std::uint64_t v = 0;
  const NumberParse result = ParseWhole(text, &v);
  if (result == NumberParse::kNotANumber) {
    throw UsageError(flag + ": not a non-negative integer: '" + text + "'");
  }
  if (result == NumberParse::kOutOfRange) {
    throw UsageError(flag + ": must be in [0, 18446744073709551615], got " + text);
  }
  return v;
}

PredictionConfig ParseVariant(const std::string& name, const std::string& flag) {
  try {
    return ParsePredictionVariant(name);
  } catch (const std::exception& e) {
    // ParsePredictionVariant's message names the variant and the accepted ones.
    throw UsageError(flag + ": " + e.what());
  }
}

std::vector<PredictionConfig> ParseVariantList(const std::string& text, const std::string& flag) {
  std::vector<PredictionConfig> out;
  std::set<std::string> seen;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string item =
        text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (item.empty()) {
      std::ostringstream os;
      os << flag << ": empty variant name in '" << text << "'";
      throw UsageError(os.str());
    }
    PredictionConfig config = ParseVariant(item, flag);
    if (!seen.insert(VariantName(config)).second) {
      throw UsageError(flag + ": variant '" + VariantName(config) + "' listed twice");
    }
    out.push_back(config);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

Scenario LoadValidScenario(const ScenarioFile& file, std::uint64_t seed) {
  Scenario scenario = file.Load(seed);
  try {
    ValidateScenario(scenario);
  } catch (const std::invalid_argument& e) {
    throw UsageError(file.path() +
                     (file.is_family() ? " (" + file.InstanceLabel(seed) + ")" : std::string()) +
                     ": invalid scenario: " + e.what());
  }
  return scenario;
}

std::string ShellQuote(const std::string& word) {
  static const char kSafe[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%";
  if (!word.empty() && word.find_first_not_of(kSafe) == std::string::npos) return word;
  std::string out = "'";
  for (char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string JoinCommandLine(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) out += ' ';
    out += ShellQuote(argv[i]);
  }
  return out;
}

std::string OneLine(const std::string& message) {
  std::string out;
  for (char c : message) {
    if (c == '\n') {
      out += "; ";
    } else if (c != '\r') {
      out += c;
    }
  }
  while (out.size() >= 2 && out.compare(out.size() - 2, 2, "; ") == 0) out.resize(out.size() - 2);
  return out;
}

int RunTool(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << OneLine(e.what()) << " (see --help)\n";
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << program << ": error: " << OneLine(e.what()) << " (see --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << OneLine(e.what()) << "\n";
    return kExitFailure;
  } catch (...) {
    std::cerr << program << ": error: unknown exception\n";
    return kExitFailure;
  }
}

}  // namespace sigmaplan::tools
