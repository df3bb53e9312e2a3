#include "services/bag/tool_flags.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "services/config/pipeline_config.h"
#include "services/nodes/node.h"

namespace sigmaplan::bag {

void AddTransportFlags(tools::FlagParser* parser) {
  parser->Add({"config", "FILE",
               "take the transport (backend, domain, DDS profiles) from this pipeline file "
               "(idl/config/pipeline.proto)",
               "none: the DDS libraries' defaults", false});
  parser->Add({"backend", "NAME",
               "DDS implementation: fastdds or cyclonedds; overrides " +
                   std::string(nodes::kBackendEnv) + " and the file's",
               "fastdds", false});
  parser->Add({"domain", "ID", "DDS domain id (0..232); overrides the file's", "0", false});
}

transport::ParticipantOptions TransportFromFlags(const tools::ParsedFlags& flags,
                                                 const std::string& participant_name) {
  transport::ParticipantOptions options;
  if (flags.Has("config")) options = LoadPipelineFile(flags.Get("config")).transport;
  options.name = participant_name;
  if (flags.Has("domain")) {
    options.domain_id = static_cast<int>(tools::ParseInt(flags.Get("domain"), "--domain", 0, 232));
  }
  std::string source = flags.Has("config") ? "transport.backend" : "";
  if (flags.Has("backend")) {
    options.backend = flags.Get("backend");
    source = "--backend";
  } else if (const char* env = std::getenv(nodes::kBackendEnv); env != nullptr && *env != '\0') {
    options.backend = env;
    source = nodes::kBackendEnv;
  }
  if (!transport::IsKnownBackend(options.backend)) {
    throw tools::UsageError(source + ": unknown DDS backend '" + options.backend +
                            "' (fastdds or cyclonedds)");
  }
  return options;
}

double ParseNumber(const std::string& text, const std::string& flag, double max, bool allow_zero) {
  char* end = nullptr;
  const double v = text.empty() || std::isspace(static_cast<unsigned char>(text[0])) != 0
                       ? std::nan("")
                       : std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw tools::UsageError(flag + ": not a number: '" + text + "'");
  }
  if (v < 0 || (v == 0 && !allow_zero) || v > max) {
    std::ostringstream range;
    range << (allow_zero ? "[0" : "(0") << ", " << max << "]";
    throw tools::UsageError(flag + ": must be in " + range.str() + ", got " + text);
  }
  return v;
}

double ParseSeconds(const std::string& text, const std::string& flag, bool allow_zero) {
  return ParseNumber(text, flag, 1e7, allow_zero);
}

}  // namespace sigmaplan::bag
