// rosbag2 bags in the sqlite3 storage as ROS 2 Humble writes them, without
// ROS and without DDS: a directory <name>/ holding <name>_0.db3 (tables
// schema, metadata, topics, messages and the index timestamp_idx, as
// rosbag2_storage_default_plugins' SqliteStorage creates them) and
// metadata.yaml (rosbag2_bagfile_information, version 5). Messages are
// opaque here: a receive time [ns since the epoch], a topic, and the
// serialised payload (for "cdr" topics the CDR bytes with their 4-byte
// encapsulation header, as rmw hands them to rosbag2).
//
// BagReader opens a bag that any Humble writer made (one or more .db3 files,
// metadata versions 4 and 5), checks metadata.yaml against the databases,
// and iterates the messages in timestamp order. A damaged or hostile bag
// gives a BagError naming the file and what is wrong; every size it reads
// is bounded (ReaderLimits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sigmaplan::bag {

/// Anything wrong with a bag, or with writing one. what() names the file.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kStorageIdentifier = "sqlite3";
inline constexpr const char* kMetadataFile = "metadata.yaml";
/// rosbag2_storage::BagMetadata::version of Humble.
inline constexpr int kMetadataVersion = 5;
/// The schema table's schema_version that Humble's SqliteStorage writes.
inline constexpr int kDbSchemaVersion = 3;
/// The schema table's ros_distro (Humble writes $ROS_DISTRO there).
inline constexpr const char* kRosDistro = "humble";

/// One topic of a bag (rosbag2_storage::TopicMetadata).
struct TopicInfo {
  std::string name;                         ///< ROS name, e.g. "/cmd_vel"
  std::string type;                         ///< ROS type, e.g. "geometry_msgs/msg/Twist"
  std::string serialization_format{"cdr"};  ///< rmw's serialisation
  std::string offered_qos_profiles;         ///< YAML text (OfferedQosProfiles)
};

/// rmw_time_t as rosbag2 stores it.
struct RmwTime {
  std::uint64_t sec{0};
  std::uint64_t nsec{0};
};

/// rmw_qos_profile_t as rosbag2 stores it, with rmw's enum values (Humble
/// rmw/types.h): history 0 system default, 1 keep last, 2 keep all;
/// reliability 0 system default, 1 reliable, 2 best effort; durability 0
/// system default, 1 transient local, 2 volatile; liveliness 0 system
/// default, 1 automatic, 3 manual by topic. The defaults are
/// rmw_qos_profile_default (rclcpp::QoS(10)), durations {0, 0} meaning
/// unspecified.
struct QosProfile {
  int history{1};
  int depth{10};
  int reliability{1};
  int durability{2};
  RmwTime deadline;
  RmwTime lifespan;
  int liveliness{0};
  RmwTime liveliness_lease_duration;
  bool avoid_ros_namespace_conventions{false};
};
inline constexpr int kRmwReliable = 1;
inline constexpr int kRmwBestEffort = 2;
inline constexpr int kRmwTransientLocal = 1;
inline constexpr int kRmwVolatile = 2;

/// The offered_qos_profiles text of these profiles, as rosbag2's recorder
/// writes it (YAML::Dump of a sequence of Rosbag2QoS): "- history: 1\n
/// depth: 10\n ...  avoid_ros_namespace_conventions: false".
std::string OfferedQosProfiles(const std::vector<QosProfile>& profiles);
/// Reads offered_qos_profiles text; empty text: no profiles. Throws
/// BagError (without a file name: the caller adds it).
std::vector<QosProfile> ParseOfferedQosProfiles(const std::string& text);

struct TopicCount {
  TopicInfo topic;
  std::uint64_t message_count{0};
};

/// rosbag2_storage::FileInformation.
struct FileInfo {
  std::string path;  ///< relative to the bag directory
  std::int64_t starting_time_ns{0};
  std::int64_t duration_ns{0};
  std::uint64_t message_count{0};
};

/// rosbag2_storage::BagMetadata: what metadata.yaml holds.
struct BagMetadata {
  int version{kMetadataVersion};
  std::string storage_identifier{kStorageIdentifier};
  std::int64_t duration_ns{0};
  /// Of the earliest message; a bag without messages has INT64_MAX (as
  /// Humble's writer leaves it).
  std::int64_t starting_time_ns{0};
  std::uint64_t message_count{0};
  std::vector<TopicCount> topics;
  std::string compression_format;
  std::string compression_mode;
  std::vector<std::string> relative_file_paths;
  std::vector<FileInfo> files;  ///< version 5
};

/// metadata.yaml's text for `metadata`, laid out as yaml-cpp emits it.
std::string MetadataYaml(const BagMetadata& metadata);
/// Reads metadata.yaml's text (versions 4 and 5); `file` names it in the
/// BagError ("FILE: line N: ..." or "FILE: KEY: ...").
BagMetadata ParseMetadataYaml(const std::string& text, const std::string& file);

/// Writes one bag: creates the directory (which must not exist) and
/// <name>_0.db3 at once, metadata.yaml on Close. Not thread-safe.
class BagWriter {
 public:
  explicit BagWriter(const std::string& directory);
  ~BagWriter();  ///< Close(), errors swallowed (call Close to see them)
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// The topic's id; a name added again with the same type returns the
  /// same id, with another type is a BagError.
  int AddTopic(const TopicInfo& topic);

  struct Message {
    int topic_id{0};
    std::int64_t time_ns{0};  ///< >= 0
    const std::uint8_t* data{nullptr};
    std::size_t size{0};
  };
  void Write(const Message& message);
  /// All in one transaction (what a recorder does with its cache).
  void Write(const std::vector<Message>& messages);

  /// Commits, closes the database and writes metadata.yaml. Idempotent.
  void Close();

  const std::string& directory() const { return directory_; }
  const std::string& db_path() const { return db_path_; }
  /// What metadata.yaml says (or will say on Close).
  BagMetadata Metadata() const;

 private:
  void WriteLocked(const Message& message);

  struct Db;
  std::string directory_;
  std::string db_file_;  ///< <name>_0.db3
  std::string db_path_;
  std::unique_ptr<Db> db_;
  std::vector<TopicCount> topics_;  ///< index = id - 1
  std::int64_t first_ns_{0};
  std::int64_t last_ns_{0};
  std::uint64_t count_{0};
  bool closed_{false};
};

/// Every size a BagReader accepts from a file.
struct ReaderLimits {
  std::size_t max_metadata_bytes{16u << 20};
  std::size_t max_topics{10'000};
  std::size_t max_files{10'000};
  std::size_t max_name_bytes{4096};          ///< topic name, type, serialisation format
  std::size_t max_qos_bytes{1u << 20};       ///< one topic's offered_qos_profiles
  std::size_t max_message_bytes{64u << 20};  ///< one message's data
};

struct BagMessage {
  std::int64_t time_ns{0};
  std::size_t topic{0};  ///< index into BagReader::topics()
  std::vector<std::uint8_t> data;
  std::size_t file{0};     ///< index into metadata().relative_file_paths
  std::int64_t row_id{0};  ///< the messages table's id in that file
};

class BagReader {
 public:
  /// Opens and checks the bag directory. Throws BagError.
  explicit BagReader(const std::string& directory, const ReaderLimits& limits = {});
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::string& directory() const { return directory_; }
  const BagMetadata& metadata() const { return metadata_; }
  /// Every topic, in metadata.yaml's order, with its message count.
  const std::vector<TopicCount>& topics() const { return metadata_.topics; }
  /// The index in topics() of `name`; -1 if none.
  int FindTopic(const std::string& name) const;
  /// Bytes of the bag directory's files.
  std::uint64_t bag_size() const { return bag_size_; }

  /// Only these topics from now on (names as in topics()); an unknown name
  /// is a BagError. Call before the first Next.
  void SetTopicFilter(const std::vector<std::string>& names);

  /// The next message in timestamp order (ties: file, then row id); false
  /// at the end. Throws BagError (a damaged file, an oversized message).
  bool Next(BagMessage* message);

 private:
  struct File;
  void Start();

  std::string directory_;
  ReaderLimits limits_;
  BagMetadata metadata_;
  std::uint64_t bag_size_{0};
  std::vector<std::unique_ptr<File>> files_;
  std::vector<bool> selected_;  ///< by topic index
  bool started_{false};
};

}  // namespace sigmaplan::bag
