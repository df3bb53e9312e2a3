// Fuzz harness: one sample as a Cyclone DDS reader receives it, with the
// corpus of fuzz_wire (the same XCDR1 bytes on the wire). The first byte
// picks the message type, the rest is the serialised payload with its
// encapsulation header; DecodeCycloneDdsSample runs Cyclone DDS's check on
// receipt, its deserialiser and the conversion. Any crash, sanitizer
// report or escaping exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "services/transport/cyclonedds/cyclonedds_participant.h"
#include "tests/fuzz/wire_types.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto type =
      static_cast<sigmaplan::msgs::MessageType>(data[0] % sigmaplan::fuzz::kWireTypes);
  std::string error;
  sigmaplan::transport::DecodeCycloneDdsSample(type, data + 1, size - 1, nullptr, &error);
  return 0;
}
