// Fuzz harness: any text as a rosbag2 bag's metadata.yaml, and as the
// offered_qos_profiles text of a topic (services/bag). A bad text must end in
// a BagError naming what is wrong; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "services/bag/bag.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    sigmaplan::bag::ParseMetadataYaml(text, "metadata.yaml");
  } catch (const sigmaplan::bag::BagError&) {
  }
  try {
    sigmaplan::bag::ParseOfferedQosProfiles(text);
  } catch (const sigmaplan::bag::BagError&) {
  }
  return 0;
}
