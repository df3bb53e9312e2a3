// The Cyclone DDS backend of the transport layer (C API, idlc types).
#pragma once

#include <memory>

#include "services/transport/transport.h"

namespace sigmaplan::transport {

/// Throws std::runtime_error if the participant cannot be created.
std::unique_ptr<Participant> CreateCycloneDdsParticipant(const ParticipantOptions& options);

}  // namespace sigmaplan::transport
