// Recording topics of a DDS domain into a bag (sigmaplan-record): one
// participant, a typed reader per topic, every sample re-serialised with the
// Fast DDS type support (the XCDR1 bytes the project's writers send) and
// stamped with its receive time; a writer thread puts them into the bag in
// batches, one transaction each.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "services/bag/bag.h"
#include "services/bag/topics.h"
#include "services/transport/transport.h"

namespace sigmaplan::bag {

struct RecorderOptions {
  transport::ParticipantOptions participant;
  std::vector<TopicSpec> topics;
  std::string output;  ///< the bag directory (must not exist)
  /// Samples waiting for the writer thread beyond this many bytes are
  /// dropped (and counted): a disk slower than the traffic cannot take all
  /// memory.
  std::size_t max_queued_bytes{256u << 20};
  /// How often the writer thread commits a batch [ms].
  int flush_period_ms{100};
};

struct TopicReport {
  std::string name;
  std::string type;
  std::uint64_t recorded{0};
  std::uint64_t refused{0};  ///< samples the reader could not convert (malformed)
  std::uint64_t dropped{0};  ///< samples dropped because the writer was behind
  std::int64_t first_ns{0};
  std::int64_t last_ns{0};
};

class Recorder {
 public:
  /// Creates the bag, the participant and the readers; recording starts
  /// at once. Throws BagError or std::runtime_error (the participant).
  explicit Recorder(const RecorderOptions& options);
  ~Recorder();  ///< Stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Removes the readers, writes what is queued and closes the bag
  /// (metadata.yaml). Idempotent; throws BagError if writing failed.
  void Stop();
  /// The writer thread's error, if writing failed (then nothing more is recorded).
  std::string error() const;
  std::vector<TopicReport> Report() const;
  const std::string& output() const { return options_.output; }

 private:
  struct Pending {
    int topic_id{0};
    std::size_t topic{0};
    std::int64_t time_ns{0};
    std::vector<std::uint8_t> data;
  };
  void Enqueue(std::size_t topic, std::int64_t time_ns, std::vector<std::uint8_t> data);
  void Refused(std::size_t topic, const std::string& what);
  void WriterLoop();
  /// The readers and the participant go, the writer thread drains and ends.
  void StopThreads();

  RecorderOptions options_;
  std::unique_ptr<BagWriter> bag_;
  std::vector<int> topic_ids_;
  std::unique_ptr<transport::Participant> participant_;
  std::vector<std::unique_ptr<transport::Reader>> readers_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Pending> queue_;
  std::size_t queued_bytes_{0};
  bool stopping_{false};
  std::string error_;
  std::vector<TopicReport> report_;
  std::thread writer_;
  bool stopped_{false};
};

/// The bag directory name rosbag2 uses by default: rosbag2_YYYY_MM_DD-HH_MM_SS (local time).
std::string DefaultBagName();

}  // namespace sigmaplan::bag
