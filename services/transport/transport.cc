#include "services/transport/transport.h"

#include <stdexcept>

#include "services/transport/fastdds/fastdds_participant.h"
#if SIGMAPLAN_WITH_CYCLONEDDS
#include "services/transport/cyclonedds/cyclonedds_participant.h"
#endif

namespace sigmaplan::transport {

std::string RosTopic(const std::string& ros_name) {
  return "rt/" + (ros_name.empty() || ros_name[0] != '/' ? ros_name : ros_name.substr(1));
}

const std::vector<std::string>& Backends() {
#if SIGMAPLAN_WITH_CYCLONEDDS
  static const std::vector<std::string> names{"fastdds", "cyclonedds"};
#else
  static const std::vector<std::string> names{"fastdds"};
#endif
  return names;
}

std::unique_ptr<Participant> CreateParticipant(const ParticipantOptions& options) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::runtime_error("transport.domain_id must be in [0, 232], got " +
                             std::to_string(options.domain_id));
  }
  if (options.backend == "fastdds") return CreateFastDdsParticipant(options);
#if SIGMAPLAN_WITH_CYCLONEDDS
  if (options.backend == "cyclonedds") return CreateCycloneDdsParticipant(options);
#endif
  std::string available;
  for (const std::string& name : Backends()) available += (available.empty() ? "" : ", ") + name;
  throw std::runtime_error("unknown transport backend '" + options.backend +
                           "' (available: " + available + ")");
}

}  // namespace sigmaplan::transport
