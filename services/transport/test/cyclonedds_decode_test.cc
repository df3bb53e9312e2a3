// Cyclone DDS's reader path on bytes a Fast DDS writer sends
// (EncodeFastDdsSample): the default message of every type is accepted,
// messages with values come back field for field, and samples Cyclone DDS
// drops on receipt (a boolean byte other than 0 or 1, a cut-off sample, a
// sequence longer than the sample) are refused. No network.
#include <gtest/gtest.h>

#include <any>
#include <cstring>
#include <string>
#include <vector>

#include "services/transport/cyclonedds/cyclonedds_participant.h"
#include "services/transport/fastdds/fastdds_participant.h"
#include "tests/fuzz/wire_types.h"

namespace sigmaplan::transport {
namespace {

using msgs::MessageType;

bool Decode(MessageType type, const std::vector<std::uint8_t>& bytes, std::any* message,
            std::string* error) {
  return DecodeCycloneDdsSample(type, bytes.data(), bytes.size(), message, error);
}

// Both vendors' reader paths take the same decision on the same bytes: the
// default message of every type is delivered by both, or refused by the
// conversion of both (a default Plan has no controls).
TEST(CycloneDdsDecode, EveryTypesDefaultMessageAsFastDdsDecidesIt) {
  int types = 0, delivered = 0;
#define SIGMAPLAN_CASE(domain, pkg, wire)                                                       \
  {                                                                                             \
    const std::vector<std::uint8_t> bytes = EncodeDefaultFastDdsSample(MessageType::k##domain); \
    std::string cyclone_error, fast_error;                                                      \
    std::any message;                                                                           \
    const bool cyclone = Decode(MessageType::k##domain, bytes, &message, &cyclone_error);       \
    const bool fast =                                                                           \
        DecodeFastDdsSample(MessageType::k##domain, bytes.data(), bytes.size(), &fast_error);   \
    EXPECT_EQ(cyclone, fast) << #domain << ": " << cyclone_error << " / " << fast_error;        \
    EXPECT_EQ(cyclone_error, fast_error) << #domain;                                            \
    if (cyclone) {                                                                              \
      EXPECT_NE(std::any_cast<msgs::domain>(&message), nullptr) << #domain;                     \
      ++delivered;                                                                              \
    }                                                                                           \
    ++types;                                                                                    \
  }
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  EXPECT_EQ(types, fuzz::kWireTypes);
  EXPECT_GE(delivered, types - 1);  // all but the Plan
}

TEST(CycloneDdsDecode, ValuesComeBackFieldForField) {
  msgs::Path path;
  path.header = {1234567890123, "map"};
  path.poses.resize(3);
  for (int i = 0; i < 3; ++i) path.poses[i] = {{7 + i, "odom"}, {0.5 * i, -1.25 * i, 0.1 * i}};
  std::any out;
  std::string error;
  ASSERT_TRUE(
      Decode(MessageType::kPath, EncodeFastDdsSample(MessageType::kPath, &path), &out, &error))
      << error;
  const msgs::Path& back = std::any_cast<const msgs::Path&>(out);
  EXPECT_EQ(back.header.stamp_ns, path.header.stamp_ns);
  EXPECT_EQ(back.header.frame_id, "map");
  ASSERT_EQ(back.poses.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back.poses[i].header.frame_id, "odom");
    EXPECT_EQ(back.poses[i].pose.x, path.poses[i].pose.x);
    EXPECT_EQ(back.poses[i].pose.y, path.poses[i].pose.y);
    EXPECT_NEAR(back.poses[i].pose.yaw, path.poses[i].pose.yaw, 1e-12);
  }
}

TEST(CycloneDdsDecode, RefusesWhatCycloneDdsDropsOnReceipt) {
  msgs::AgentDetections d;
  d.header = {1, "map"};
  d.detections.resize(1);
  d.detections[0].has_covariance = true;
  const std::vector<std::uint8_t> good = EncodeFastDdsSample(MessageType::kAgentDetections, &d);
  std::string error;
  ASSERT_TRUE(Decode(MessageType::kAgentDetections, good, nullptr, &error)) << error;

  // The boolean has_covariance: the only byte 0x01 after the header's.
  std::vector<std::uint8_t> bad_bool = good;
  std::size_t at = bad_bool.size();
  for (std::size_t i = bad_bool.size(); i-- > 4;) {
    if (bad_bool[i] == 1) at = i;
    if (at != bad_bool.size()) break;
  }
  ASSERT_LT(at, bad_bool.size());
  bad_bool[at] = 2;
  EXPECT_FALSE(Decode(MessageType::kAgentDetections, bad_bool, nullptr, &error));

  const std::vector<std::uint8_t> cut(good.begin(), good.end() - 9);
  EXPECT_FALSE(Decode(MessageType::kAgentDetections, cut, nullptr, &error));

  // The detections' length (after the header: stamp 8, frame "map" 4 + 4)
  // made far larger than the sample.
  std::vector<std::uint8_t> long_seq = good;
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(long_seq.data() + 4 + 16, &huge, sizeof huge);
  EXPECT_FALSE(Decode(MessageType::kAgentDetections, long_seq, nullptr, &error));
  EXPECT_NE(error.find("dds_stream_normalize"), std::string::npos) << error;

  const std::vector<std::uint8_t> xcdr2{0x00, 0x07, 0x00, 0x00};
  EXPECT_FALSE(Decode(MessageType::kAgentDetections, xcdr2, nullptr, &error));
  EXPECT_EQ(error, "not an XCDR1 encapsulation header");
}

}  // namespace
}  // namespace sigmaplan::transport
