// A bag's messages as the project's domain messages: decoding with the Fast
// DDS type support (every failure caught, the readers' size ceilings), a
// one-line text form, and CSV rows of the main numeric fields.
#pragma once

#include <any>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "services/transport/messages.h"

namespace sigmaplan::bag {

/// The domain message of `type` in `data` (CDR with its encapsulation
/// header); false with *error set if a reader would refuse the sample.
bool DecodeMessage(msgs::MessageType type, const std::vector<std::uint8_t>& data, std::any* message,
                   std::string* error);

/// `message` serialised as the project's Fast DDS writers send it.
std::vector<std::uint8_t> EncodeMessage(msgs::MessageType type, const std::any& message);

/// A short one-line text form of a decoded message, e.g. for a Twist
/// "linear (0.5, 0, 0) angular (0, 0, 0.1)".
std::string Describe(msgs::MessageType type, const std::any& message);

/// "1700000000.123456789": seconds since the epoch, nanosecond digits.
std::string FormatTime(std::int64_t ns);

/// CSV of one topic: the header line and rows for one message (several for
/// per-agent types: one row per detection, belief, agent or transform, or
/// one with empty agent columns when there is none). Types without a
/// flattened form get "time_ns,bytes". Rows end without a newline.
class CsvFormat {
 public:
  explicit CsvFormat(msgs::MessageType type);
  /// Whether the type has its own columns (else time and size only).
  bool flattened() const { return flattened_; }
  std::string Header() const;
  /// `message` null: the generic form (time, size).
  std::vector<std::string> Rows(std::int64_t time_ns, const std::any* message,
                                std::size_t bytes) const;

 private:
  msgs::MessageType type_;
  bool flattened_;
};

/// A CSV field: quoted (RFC 4180) when it holds a comma, quote or newline.
std::string CsvField(const std::string& text);
/// A double with the fewest digits that read back to the same value.
std::string FormatDouble(double value);

}  // namespace sigmaplan::bag
