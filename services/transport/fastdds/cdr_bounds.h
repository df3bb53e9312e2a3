// A check of a serialised sample (XCDR1, as Fast DDS receives it) before
// the generated deserialiser sees it: every sequence must fit the bytes
// left at its element's smallest serialised size.
//
// Fast CDR (1.0) sizes a sequence before it reads the elements, and checks
// only that the sample has one byte left per element. A sequence of structs
// then costs sizeof(element) bytes of memory, constructed, per byte of the
// sample: a 16 MiB nav_msgs/Path claiming 16 million poses took 2.4-2.7 s
// to refuse (the planner peaked at 1.65 GB and stopped the robot for
// 2.25 s), a 1 MiB tf message 150-200 ms. The walk below follows the
// sample field by field (the layout of idl/dds, alignment as CDR has it),
// allocates nothing, and refuses a sequence of n elements when n times the
// element's smallest size (padding not counted) exceeds the bytes left: no
// valid sample can be refused, and the deserialiser's allocations are bounded
// by the size of the sample.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "services/transport/messages.h"

namespace sigmaplan::transport::fastdds {

enum class CdrCheck {
  kPasses,          ///< the deserialiser may have it
  kTruncated,       ///< it ends inside a field
  kSequenceTooLong  ///< a sequence claims more elements than the bytes left can hold
};

/// Walks `data` (a serialised sample of `type`, the 4-byte encapsulation
/// header first); *why says what was found unless it passes. A sample whose
/// encapsulation is not plain CDR (big or little endian, with or without the
/// parameter list flag) passes: the deserialiser refuses it.
CdrCheck CheckSequenceLengths(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                              std::string* why);

}  // namespace sigmaplan::transport::fastdds
