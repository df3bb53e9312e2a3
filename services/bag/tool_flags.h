// Flags shared by sigmaplan-record and sigmaplan-bag play: where the
// participant goes (--config, --backend, --domain) and durations.
#pragma once

#include <string>

#include "services/tools/cli.h"
#include "services/transport/transport.h"

namespace sigmaplan::bag {

/// Adds --config FILE, --backend NAME and --domain ID.
void AddTransportFlags(tools::FlagParser* parser);

/// The participant of a tool: the transport of the --config pipeline file
/// (its profiles and Cyclone DDS configuration) or the library defaults
/// (FASTRTPS_DEFAULT_PROFILES_FILE, CYCLONEDDS_URI); the backend from
/// --backend, else $SIGMAPLAN_DDS_BACKEND, else the file's, else fastdds;
/// the domain from --domain, else the file's, else 0 (ROS 2's default).
/// Throws tools::UsageError or ConfigError.
transport::ParticipantOptions TransportFromFlags(const tools::ParsedFlags& flags,
                                                 const std::string& participant_name);

/// A number in (0, max] ([0, max] with allow_zero), strictly parsed (the
/// whole text, finite); UsageError naming `flag`.
double ParseNumber(const std::string& text, const std::string& flag, double max,
                   bool allow_zero = false);
/// Seconds: ParseNumber up to 1e7.
double ParseSeconds(const std::string& text, const std::string& flag, bool allow_zero = false);

}  // namespace sigmaplan::bag
