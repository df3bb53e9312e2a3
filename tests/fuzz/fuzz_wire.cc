// Fuzz harness: one sample as a Fast DDS reader receives it. The first byte
// picks the message type, the rest is the serialised payload (with its
// encapsulation header); DecodeFastDdsSample runs the size ceiling, the
// generated deserialiser and the conversion exactly as a reader does. Any
// crash, sanitizer report or escaping exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "services/transport/fastdds/fastdds_participant.h"
#include "tests/fuzz/wire_types.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto type =
      static_cast<sigmaplan::msgs::MessageType>(data[0] % sigmaplan::fuzz::kWireTypes);
  std::string error;
  sigmaplan::transport::DecodeFastDdsSample(type, data + 1, size - 1, &error);
  return 0;
}
