#include "services/bag/recorder.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <system_error>
#include <utility>

#include "services/bag/codec.h"
#include "services/transport/fastdds/fastdds_participant.h"

namespace sigmaplan::bag {
namespace {

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// A reader of `spec`'s domain type; `sink` gets each received message (a
/// const msgs::<type>*).
std::unique_ptr<transport::Reader> Subscribe(transport::Participant* participant,
                                             const TopicSpec& spec,
                                             std::function<void(const void*)> sink,
                                             transport::ErrorCallback on_error) {
  const std::string topic = transport::RosTopic(spec.name);
  switch (spec.type) {
#define SIGMAPLAN_CASE(domain, pkg, wire)           \
  case msgs::MessageType::k##domain:                \
    return participant->CreateReader<msgs::domain>( \
        topic, spec.qos, [sink](const msgs::domain& m) { sink(&m); }, std::move(on_error));
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

}  // namespace

std::string DefaultBagName() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char name[64];
  std::strftime(name, sizeof name, "rosbag2_%Y_%m_%d-%H_%M_%S", &tm);
  return name;
}

Recorder::Recorder(const RecorderOptions& options) : options_(options) {
  bag_ = std::make_unique<BagWriter>(options.output);
  for (const TopicSpec& spec : options.topics) {
    topic_ids_.push_back(
        bag_->AddTopic({spec.name, RosTypeName(spec.type), "cdr", OfferedQosProfilesOf(spec.qos)}));
    TopicReport report;
    report.name = spec.name;
    report.type = RosTypeName(spec.type);
    report_.push_back(report);
  }
  writer_ = std::thread([this] { WriterLoop(); });
  try {
    participant_ = transport::CreateParticipant(options.participant);
    participant_->AnnounceRosNode("sigmaplan_recorder");
    for (std::size_t i = 0; i < options.topics.size(); ++i) {
      const msgs::MessageType type = options.topics[i].type;
      readers_.push_back(Subscribe(
          participant_.get(), options.topics[i],
          [this, i, type](const void* message) {
            const std::int64_t received = NowNs();
            std::vector<std::uint8_t> data;
            try {
              data = transport::EncodeFastDdsSample(type, message);
            } catch (const std::exception& e) {
              Refused(i, std::string("cannot serialise: ") + e.what());
              return;
            }
            Enqueue(i, received, std::move(data));
          },
          [this, i](const std::string& what) { Refused(i, what); }));
    }
  } catch (...) {
    // Nothing recorded: the bag directory made above goes again.
    StopThreads();
    const std::string directory = bag_->directory();
    bag_.reset();
    std::error_code ec;
    std::filesystem::remove_all(directory, ec);
    throw;
  }
}

Recorder::~Recorder() {
  try {
    Stop();
  } catch (const std::exception& e) {
    std::cerr << "sigmaplan-record: " << e.what() << "\n";
  }
}

void Recorder::Enqueue(std::size_t topic, std::int64_t time_ns, std::vector<std::uint8_t> data) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || !error_.empty() || queued_bytes_ + data.size() > options_.max_queued_bytes) {
      ++report_[topic].dropped;
      return;
    }
    queued_bytes_ += data.size();
    queue_.push_back({topic_ids_[topic], topic, time_ns, std::move(data)});
  }
}

void Recorder::Refused(std::size_t topic, const std::string& what) {
  std::uint64_t refused = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    refused = ++report_[topic].refused;
  }
  // The first few, then every power of ten.
  bool log = refused <= 10;
  for (std::uint64_t p = 100; !log && p <= refused; p *= 10) log = refused == p;
  if (log) {
    std::cerr << "sigmaplan-record: " << options_.topics[topic].name << ": refused sample "
              << refused << ": " << what << "\n";
  }
}

void Recorder::WriterLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, std::chrono::milliseconds(options_.flush_period_ms),
                   [this] { return stopping_; });
    if (queue_.empty()) {
      if (stopping_) return;
      continue;
    }
    std::deque<Pending> batch;
    batch.swap(queue_);
    queued_bytes_ = 0;
    lock.unlock();
    std::vector<BagWriter::Message> messages;
    messages.reserve(batch.size());
    for (const Pending& p : batch) {
      messages.push_back({p.topic_id, p.time_ns, p.data.data(), p.data.size()});
    }
    std::string error;
    try {
      bag_->Write(messages);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    if (!error.empty()) {
      error_ = error;
      for (const Pending& p : batch) ++report_[p.topic].dropped;
      return;
    }
    for (const Pending& p : batch) {
      TopicReport& r = report_[p.topic];
      if (r.recorded == 0 || p.time_ns < r.first_ns) r.first_ns = p.time_ns;
      if (r.recorded == 0 || p.time_ns > r.last_ns) r.last_ns = p.time_ns;
      ++r.recorded;
    }
  }
}

void Recorder::StopThreads() {
  stopped_ = true;
  // No callback runs once the readers are gone.
  readers_.clear();
  participant_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  writer_.join();
}

void Recorder::Stop() {
  if (stopped_) return;
  StopThreads();
  bag_->Close();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty()) throw BagError(error_);
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::vector<TopicReport> Recorder::Report() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return report_;
}

}  // namespace sigmaplan::bag
