// The Fast DDS backend of the transport layer.
#pragma once

#include <any>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "services/transport/transport.h"

namespace sigmaplan::transport {

/// Throws std::runtime_error if the participant cannot be created.
std::unique_ptr<Participant> CreateFastDdsParticipant(const ParticipantOptions& options);

/// What a Fast DDS reader of `type` does with one received sample (the
/// serialised payload with its encapsulation header): the size ceiling, the
/// generated deserialiser with every failure caught, then the conversion to
/// the domain type. True if a reader would deliver it; otherwise *error
/// says why. No participant needed: for the fuzz harnesses and their corpus.
bool DecodeFastDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                         std::string* error);

/// As above; on success *message (when not null) holds the domain message,
/// a msgs::<domain type of `type`> (e.g. msgs::Twist for kTwist).
bool DecodeFastDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                         std::any* message, std::string* error);

/// `message` (a const msgs::<domain type of `type`>*) serialised as a Fast
/// DDS writer of `type` sends it: the encapsulation header, then XCDR1.
/// Throws std::runtime_error if the type support refuses it.
std::vector<std::uint8_t> EncodeFastDdsSample(msgs::MessageType type, const void* message);

/// A valid serialised sample of `type` (a default message), as a writer
/// sends it: the seeds of the fuzz corpus.
std::vector<std::uint8_t> EncodeDefaultFastDdsSample(msgs::MessageType type);

}  // namespace sigmaplan::transport
