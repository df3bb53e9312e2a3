// Writes the wire harness's seed corpus: for every message type, its index
// byte followed by a default message as a Fast DDS writer serialises it.
//   write_wire_seeds DIR
#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "services/transport/fastdds/fastdds_participant.h"
#include "tests/fuzz/wire_types.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_wire_seeds DIR\n";
    return 2;
  }
  for (int t = 0; t < sigmaplan::fuzz::kWireTypes; ++t) {
    const std::vector<std::uint8_t> sample = sigmaplan::transport::EncodeDefaultFastDdsSample(
        static_cast<sigmaplan::msgs::MessageType>(t));
    std::ofstream out(std::string(argv[1]) + "/type" + std::to_string(t) + ".bin",
                      std::ios::binary);
    const char index = static_cast<char>(t);
    out.write(&index, 1);
    out.write(reinterpret_cast<const char*>(sample.data()),
              static_cast<std::streamsize>(sample.size()));
    std::string error;
    const bool ok = sigmaplan::transport::DecodeFastDdsSample(
        static_cast<sigmaplan::msgs::MessageType>(t), sample.data(), sample.size(), &error);
    std::cout << "type " << t << ": " << sample.size() << " bytes, "
              << (ok ? "delivered" : "refused: " + error) << "\n";
  }
  std::cout << "wrote " << sigmaplan::fuzz::kWireTypes << " seeds to " << argv[1] << "\n";
  return 0;
}
