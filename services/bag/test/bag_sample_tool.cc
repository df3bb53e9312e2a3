// Test tool of the recording tests:
//   bag_sample_tool write DIR ROUNDS PERIOD_MS   a bag of known messages (sample_messages.h)
//   bag_sample_tool topics                       their --topics list for sigmaplan-record
//   bag_sample_tool compare SENT RECORDED        every topic of SENT is in RECORDED with
//                                                the same type and, in order, the
//                                                payloads that playing and recording
//                                                make of SENT's (below), each decoding;
//                                                the recorded time span of each topic is
//                                                the sent one within 0.2 s
// Playing decodes a message and sends it again; recording decodes what it
// receives and serialises it again. That gives the sent bytes, except that
// a yaw goes through its quaternion and back twice (atan2 of the sine and
// cosine may differ from the yaw in the last bit). So a recorded payload
// must equal the sent one after two decode-encode round trips.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "services/bag/bag.h"
#include "services/bag/codec.h"
#include "services/bag/test/sample_messages.h"
#include "services/bag/topics.h"

using namespace sigmaplan;
using namespace sigmaplan::bag;

namespace {

struct Series {
  std::string type;
  std::string qos;
  std::vector<std::int64_t> times;
  std::vector<std::vector<std::uint8_t>> payloads;
};

std::map<std::string, Series> ReadAll(const std::string& dir) {
  BagReader reader(dir);
  std::map<std::string, Series> out;
  for (const TopicCount& t : reader.topics()) {
    out[t.topic.name].type = t.topic.type;
    out[t.topic.name].qos = t.topic.offered_qos_profiles;
  }
  BagMessage m;
  while (reader.Next(&m)) {
    Series& s = out[reader.topics()[m.topic].topic.name];
    s.times.push_back(m.time_ns);
    s.payloads.push_back(m.data);
  }
  return out;
}

int Compare(const std::string& sent_dir, const std::string& recorded_dir) {
  const std::map<std::string, Series> sent = ReadAll(sent_dir);
  const std::map<std::string, Series> recorded = ReadAll(recorded_dir);
  std::size_t messages = 0, identical = 0;
  for (const auto& [name, s] : sent) {
    const auto it = recorded.find(name);
    if (it == recorded.end()) {
      std::cout << "FAIL: " << name << " is not in the recorded bag\n";
      return 1;
    }
    const Series& r = it->second;
    if (r.type != s.type) {
      std::cout << "FAIL: " << name << " recorded as " << r.type << ", sent as " << s.type << "\n";
      return 1;
    }
    if (r.payloads.size() != s.payloads.size()) {
      std::cout << "FAIL: " << name << ": " << r.payloads.size() << " messages recorded, "
                << s.payloads.size() << " sent\n";
      return 1;
    }
    msgs::MessageType type{};
    if (!MessageTypeFromRosName(r.type, &type)) {
      std::cout << "FAIL: " << name << ": unknown type " << r.type << "\n";
      return 1;
    }
    for (std::size_t i = 0; i < r.payloads.size(); ++i) {
      std::any decoded;
      std::string error;
      if (!DecodeMessage(type, r.payloads[i], &decoded, &error)) {
        std::cout << "FAIL: " << name << ": recorded message " << i << " does not decode: " << error
                  << "\n";
        return 1;
      }
      std::any sent_message;
      if (!DecodeMessage(type, s.payloads[i], &sent_message, &error)) {
        std::cout << "FAIL: " << name << ": sent message " << i << " does not decode: " << error
                  << "\n";
        return 1;
      }
      std::any played;
      if (!DecodeMessage(type, EncodeMessage(type, sent_message), &played, &error)) {
        std::cout << "FAIL: " << name << ": sent message " << i
                  << " does not decode again: " << error << "\n";
        return 1;
      }
      if (r.payloads[i] != EncodeMessage(type, played)) {
        std::cout << "FAIL: " << name << ": message " << i << " differs:\n  sent     "
                  << Describe(type, sent_message) << "\n  recorded " << Describe(type, decoded)
                  << "\n";
        return 1;
      }
      if (r.payloads[i] == s.payloads[i]) ++identical;
      if (i > 0 && r.times[i] < r.times[i - 1]) {
        std::cout << "FAIL: " << name << ": receive times go back at message " << i << "\n";
        return 1;
      }
    }
    if (ParseOfferedQosProfiles(r.qos).size() != 1) {
      std::cout << "FAIL: " << name << ": the recorded offered_qos_profiles is not one profile\n";
      return 1;
    }
    if (s.times.size() >= 2) {
      const double sent_span = static_cast<double>(s.times.back() - s.times.front()) * 1e-9;
      const double recorded_span = static_cast<double>(r.times.back() - r.times.front()) * 1e-9;
      if (std::abs(sent_span - recorded_span) > 0.2) {
        std::cout << "FAIL: " << name << ": sent over " << sent_span << " s, recorded over "
                  << recorded_span << " s\n";
        return 1;
      }
    }
    messages += s.payloads.size();
  }
  std::cout << "compare: " << sent.size() << " topics, " << messages
            << " messages recorded as sent (the same payloads in order, each decoding; "
            << identical << " of them byte for byte the sent ones)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  try {
    if (command == "write" && argc == 5) {
      const int rounds = std::atoi(argv[3]);
      const long period_ms = std::atol(argv[4]);
      const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count();
      samples::WriteSampleBag(argv[2], rounds, now, period_ms * 1'000'000);
      return 0;
    }
    if (command == "topics" && argc == 2) {
      std::cout << samples::SampleTopicList() << "\n";
      return 0;
    }
    if (command == "compare" && argc == 4) return Compare(argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::cout << "FAIL: " << e.what() << "\n";
    return 1;
  }
  std::cerr
      << "usage: bag_sample_tool write DIR ROUNDS PERIOD_MS | topics | compare SENT RECORDED\n";
  return 2;
}
