// The Cyclone DDS backend of the transport layer (C API, idlc types).
#pragma once

#include <any>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "services/transport/transport.h"

namespace sigmaplan::transport {

/// Throws std::runtime_error if the participant cannot be created.
std::unique_ptr<Participant> CreateCycloneDdsParticipant(const ParticipantOptions& options);

/// One serialised sample of `type` (its 4-byte encapsulation header, then
/// XCDR1) through what a Cyclone DDS reader does with it: the library's
/// check on receipt (dds_stream_normalize), its deserialiser, then the
/// conversion. False with *error set where any of them refuses it; else
/// true, with the domain message in *message if that is not null. For the
/// fuzz harness and tests; needs no participant.
bool DecodeCycloneDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                            std::any* message, std::string* error);

}  // namespace sigmaplan::transport
