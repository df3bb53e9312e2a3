// The bag library: writer -> reader round trips, the schema and
// metadata.yaml against what ROS 2 Humble's rosbag2 writes, and damaged or
// hostile bags, each refused with an error naming the file and the fault.
//
// The expectations below were written by hand from rosbag2's sources on its
// humble branch (commit d256a5b, release 0.15.x):
//  * rosbag2_storage_default_plugins/src/rosbag2_storage_default_plugins/
//    sqlite/sqlite_storage.cpp, SqliteStorage::initialize(), lines 361-398:
//    the CREATE TABLE statements of schema, metadata, topics and messages,
//    the index timestamp_idx, and the schema row (schema_version 3,
//    $ROS_DISTRO); sqlite_storage.hpp line 142: kDBSchemaVersion_ = 3;
//  * rosbag2_storage/src/rosbag2_storage/metadata_io.cpp: the keys of
//    TopicMetadata (lines 55-63), TopicInformation (82-88), FileInformation
//    (129-137), durations {nanoseconds} (153-158), times
//    {nanoseconds_since_epoch} (170-175), BagMetadata (189-204), all under
//    rosbag2_bagfile_information (line 240); bag_metadata.hpp: version 5;
//  * rosbag2_cpp/src/rosbag2_cpp/writers/sequential_writer.cpp: the file
//    name <dir name>_0.db3 (lines 124, 253-261), file names relative to the
//    bag (strip_parent_path, 43-46), starting_time nanoseconds::max() until
//    the first message (77-78);
//  * rosbag2_transport/src/rosbag2_transport/qos.cpp lines 66-80 (the keys
//    of a QoS profile) and test/rosbag2_transport/test_qos.cpp lines 43-58
//    (the text of a serialised rclcpp::QoS(10) profile).
#include "services/bag/bag.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <any>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "services/bag/codec.h"
#include "services/bag/test/sample_messages.h"
#include "services/bag/topics.h"
#include "services/bag/yaml.h"
#include "services/tools/cli.h"
#include "services/transport/fastdds/fastdds_participant.h"

namespace sigmaplan::bag {
namespace {

namespace fs = std::filesystem;

class BagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "sigmaplan_bag_test_XXXXXX").string();
    ASSERT_NE(mkdtemp(templ.data()), nullptr);
    root_ = templ;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string Path(const std::string& name) const { return (fs::path(root_) / name).string(); }

  /// A sample bag at root/name: 3 rounds of the sample topics.
  std::string SampleBag(const std::string& name = "bag") {
    const std::string dir = Path(name);
    samples::WriteSampleBag(dir, 3, 1'700'000'000'000'000'000, 50'000'000);
    return dir;
  }

  /// The error BagReader gives for `dir` (fails the test if none).
  static std::string OpenError(const std::string& dir, const ReaderLimits& limits = {}) {
    try {
      BagReader reader(dir, limits);
      BagMessage m;
      while (reader.Next(&m)) {
      }
    } catch (const BagError& e) {
      return e.what();
    }
    ADD_FAILURE() << dir << " opened and read without an error";
    return "";
  }

  static void Sql(const std::string& db_path, const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
    char* error = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
        << (error != nullptr ? error : "");
    sqlite3_free(error);
    sqlite3_close(db);
  }

  static std::string ReadFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static void WriteFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  /// Replaces the first `from` in `path` by `to`.
  static void Edit(const std::string& path, const std::string& from, const std::string& to) {
    std::string text = ReadFile(path);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << path;
    text.replace(at, from.size(), to);
    WriteFile(path, text);
  }

  std::string root_;
};

#define EXPECT_HAS(text, fragment) \
  EXPECT_NE(std::string(text).find(fragment), std::string::npos) << "message: " << (text)

// ---------------------------------------------------------------- round trip

TEST_F(BagTest, WriterToReaderRoundTrip) {
  const std::string dir = Path("round_trip");
  const std::vector<samples::SampleMessage> sent =
      samples::SampleMessages(4, 1'700'000'000'000'000'000, 50'000'000);
  samples::WriteSampleBag(dir, 4, 1'700'000'000'000'000'000, 50'000'000);

  BagReader reader(dir);
  const auto& topics = samples::SampleTopics();
  const BagMetadata& m = reader.metadata();
  EXPECT_EQ(m.version, 5);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.message_count, sent.size());
  EXPECT_EQ(m.starting_time_ns, sent.front().time_ns);
  EXPECT_EQ(m.duration_ns, sent.back().time_ns - sent.front().time_ns);
  ASSERT_EQ(m.relative_file_paths, std::vector<std::string>{"round_trip_0.db3"});
  ASSERT_EQ(m.files.size(), 1u);
  EXPECT_EQ(m.files[0].message_count, sent.size());
  ASSERT_EQ(reader.topics().size(), topics.size());
  for (std::size_t t = 0; t < topics.size(); ++t) {
    EXPECT_EQ(reader.topics()[t].topic.name, topics[t].name);
    EXPECT_EQ(reader.topics()[t].topic.type, RosTypeName(topics[t].type));
    EXPECT_EQ(reader.topics()[t].topic.serialization_format, "cdr");
    EXPECT_EQ(reader.topics()[t].message_count, 4u);
  }
  EXPECT_EQ(reader.topics()[0].topic.type, "geometry_msgs/msg/Twist");

  BagMessage got;
  std::size_t i = 0;
  while (reader.Next(&got)) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(got.time_ns, sent[i].time_ns);
    EXPECT_EQ(reader.topics()[got.topic].topic.name, topics[sent[i].topic].name);
    EXPECT_EQ(got.data, sent[i].data);
    // The 4-byte encapsulation header of little-endian plain CDR, as a
    // Fast DDS writer (and rmw) sends it.
    ASSERT_GE(got.data.size(), 4u);
    EXPECT_EQ(got.data[0], 0x00);
    EXPECT_EQ(got.data[1], 0x01);
    std::any decoded;
    std::string error;
    ASSERT_TRUE(DecodeMessage(topics[sent[i].topic].type, got.data, &decoded, &error)) << error;
    EXPECT_EQ(Describe(topics[sent[i].topic].type, decoded),
              Describe(topics[sent[i].topic].type, sent[i].message));
    ++i;
  }
  EXPECT_EQ(i, sent.size());
}

TEST_F(BagTest, MessagesComeInTimestampOrderWhateverTheWriteOrder) {
  const std::string dir = Path("unordered");
  {
    BagWriter w(dir);
    const int a = w.AddTopic({"/a", "geometry_msgs/msg/Twist", "cdr", ""});
    const int b = w.AddTopic({"/b", "nav_msgs/msg/Odometry", "cdr", ""});
    EXPECT_EQ(w.AddTopic({"/a", "geometry_msgs/msg/Twist", "cdr", ""}), a);
    const std::uint8_t bytes[] = {1, 2, 3};
    for (const auto& [topic, t] : std::vector<std::pair<int, std::int64_t>>{
             {a, 300}, {b, 100}, {a, 200}, {b, 200}, {a, 50}}) {
      w.Write({topic, t, bytes, sizeof bytes});
    }
    w.Write({a, 400, nullptr, 0});  // an empty message is an empty blob
    w.Close();
    w.Close();  // idempotent
  }
  BagReader r(dir);
  EXPECT_EQ(r.metadata().starting_time_ns, 50);
  EXPECT_EQ(r.metadata().duration_ns, 350);
  std::vector<std::int64_t> times;
  BagMessage m;
  while (r.Next(&m)) times.push_back(m.time_ns);
  EXPECT_EQ(times, (std::vector<std::int64_t>{50, 100, 200, 200, 300, 400}));

  BagReader only_b(dir);
  only_b.SetTopicFilter({"/b"});
  times.clear();
  while (only_b.Next(&m)) times.push_back(m.time_ns);
  EXPECT_EQ(times, (std::vector<std::int64_t>{100, 200}));
  BagReader bad_filter(dir);
  try {
    bad_filter.SetTopicFilter({"/nope"});
    ADD_FAILURE() << "unknown topic accepted";
  } catch (const BagError& e) {
    EXPECT_HAS(e.what(), "no topic /nope in the bag (it has: /a, /b)");
  }
}

TEST_F(BagTest, AnEmptyBagAsHumbleLeavesIt) {
  const std::string dir = Path("empty");
  {
    BagWriter w(dir);
    w.AddTopic({"/cmd_vel", "geometry_msgs/msg/Twist", "cdr", ""});
  }  // closed by the destructor
  BagReader r(dir);
  EXPECT_EQ(r.metadata().message_count, 0u);
  EXPECT_EQ(r.metadata().starting_time_ns, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(r.metadata().duration_ns, 0);
  BagMessage m;
  EXPECT_FALSE(r.Next(&m));
}

TEST_F(BagTest, WriterRefusesBadUse) {
  const std::string dir = Path("used");
  BagWriter w(dir);
  const int id = w.AddTopic({"/x", "geometry_msgs/msg/Twist", "cdr", ""});
  EXPECT_THROW(w.AddTopic({"/x", "nav_msgs/msg/Odometry", "cdr", ""}), BagError);
  EXPECT_THROW(w.AddTopic({"", "nav_msgs/msg/Odometry", "cdr", ""}), BagError);
  EXPECT_THROW(w.Write({id + 1, 1, nullptr, 0}), BagError);
  EXPECT_THROW(w.Write({id, -1, nullptr, 0}), BagError);
  w.Close();
  EXPECT_THROW(w.Write({id, 1, nullptr, 0}), BagError);
  try {
    BagWriter again(dir);
    ADD_FAILURE() << "an existing directory was written into";
  } catch (const BagError& e) {
    EXPECT_HAS(e.what(), "already exists");
  }
}

// ---------------------------------------------------------------- Humble's format

TEST_F(BagTest, SchemaIsHumbles) {
  const std::string dir = SampleBag("schema");
  const std::string db_path = dir + "/schema_0.db3";
  ASSERT_TRUE(fs::is_regular_file(db_path));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::vector<std::string> rows;
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(db, "SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY rowid",
                         -1, &s, nullptr),
      SQLITE_OK);
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < 4; ++c) {
      row += (c == 0 ? "" : " | ") +
             std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, c)));
    }
    rows.push_back(row);
  }
  sqlite3_finalize(s);
  // SQLite keeps each CREATE statement's text without the final ';'.
  const std::vector<std::string> humble = {
      "table | schema | schema | CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,"
      "ros_distro TEXT NOT NULL)",
      "table | metadata | metadata | CREATE TABLE metadata(id INTEGER PRIMARY KEY,"
      "metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL)",
      "table | topics | topics | CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,"
      "type TEXT NOT NULL,serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)",
      "table | messages | messages | CREATE TABLE messages(id INTEGER PRIMARY KEY,"
      "topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL)",
      "index | timestamp_idx | messages | CREATE INDEX timestamp_idx ON messages (timestamp ASC)",
  };
  EXPECT_EQ(rows, humble);

  ASSERT_EQ(
      sqlite3_prepare_v2(db, "SELECT schema_version, ros_distro FROM schema", -1, &s, nullptr),
      SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 3);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)), "humble");
  EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
  sqlite3_finalize(s);
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM metadata", -1, &s, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 0);  // Humble leaves it empty
  sqlite3_finalize(s);
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "SELECT id, name, type, serialization_format FROM topics "
                               "ORDER BY id LIMIT 1",
                               -1, &s, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 1);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)), "/cmd_vel");
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 2)), "geometry_msgs/msg/Twist");
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 3)), "cdr");
  sqlite3_finalize(s);
  sqlite3_close(db);
  // Nothing else in the directory.
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"metadata.yaml", "schema_0.db3"}));
}

TEST_F(BagTest, QosProfilesTextIsRosbag2s) {
  // test_qos.cpp, supports_version_4: rclcpp::QoS(10) as rosbag2 stores it
  // (YAML::Dump writes no final newline).
  EXPECT_EQ(OfferedQosProfilesOf(transport::kRos2Default),
            "- history: 1\n"
            "  depth: 10\n"
            "  reliability: 1\n"
            "  durability: 2\n"
            "  deadline:\n"
            "    sec: 0\n"
            "    nsec: 0\n"
            "  lifespan:\n"
            "    sec: 0\n"
            "    nsec: 0\n"
            "  liveliness: 0\n"
            "  liveliness_lease_duration:\n"
            "    sec: 0\n"
            "    nsec: 0\n"
            "  avoid_ros_namespace_conventions: false");
  const std::vector<QosProfile> back = ParseOfferedQosProfiles(OfferedQosProfilesOf(
      {transport::Reliability::kBestEffort, transport::Durability::kTransientLocal, 7}));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].reliability, kRmwBestEffort);
  EXPECT_EQ(back[0].durability, kRmwTransientLocal);
  EXPECT_EQ(back[0].depth, 7);
  EXPECT_TRUE(ParseOfferedQosProfiles("").empty());
  // What `ros2 bag record` writes for a publisher seen in the graph (history
  // unknown, depth 0, infinite durations), two of them.
  const std::string recorded =
      "- history: 3\n  depth: 0\n  reliability: 2\n  durability: 2\n  deadline:\n"
      "    sec: 9223372036854775807\n    nsec: 999999999\n  lifespan:\n"
      "    sec: 9223372036854775807\n    nsec: 999999999\n  liveliness: 1\n"
      "  liveliness_lease_duration:\n    sec: 9223372036854775807\n    nsec: 999999999\n"
      "  avoid_ros_namespace_conventions: false\n- history: 3\n  depth: 0\n  reliability: 1\n"
      "  durability: 1";
  const std::vector<QosProfile> two = ParseOfferedQosProfiles(recorded);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].reliability, kRmwBestEffort);
  EXPECT_EQ(two[0].deadline.sec, 9223372036854775807ULL);
  EXPECT_EQ(two[1].durability, kRmwTransientLocal);
  EXPECT_THROW(ParseOfferedQosProfiles("- history: x"), BagError);
}

TEST_F(BagTest, MetadataYamlIsHumbles) {
  const std::string dir = Path("meta");
  {
    BagWriter w(dir);
    const int id = w.AddTopic({"/cmd_vel", "geometry_msgs/msg/Twist", "cdr",
                               OfferedQosProfilesOf(transport::kRos2Default)});
    w.AddTopic({"/tf_static", "tf2_msgs/msg/TFMessage", "cdr", ""});
    const std::uint8_t bytes[] = {0, 1, 0, 0};
    w.Write({id, 1'000'000'000'000'000'001, bytes, sizeof bytes});
    w.Write({id, 1'000'000'000'500'000'001, bytes, sizeof bytes});
  }
  const std::string qos =
      "- history: 1\\n  depth: 10\\n  reliability: 1\\n  durability: 2\\n  deadline:\\n"
      "    sec: 0\\n    nsec: 0\\n  lifespan:\\n    sec: 0\\n    nsec: 0\\n  liveliness: 0\\n"
      "  liveliness_lease_duration:\\n    sec: 0\\n    nsec: 0\\n"
      "  avoid_ros_namespace_conventions: false";
  EXPECT_EQ(ReadFile(dir + "/metadata.yaml"),
            "rosbag2_bagfile_information:\n"
            "  version: 5\n"
            "  storage_identifier: sqlite3\n"
            "  duration:\n"
            "    nanoseconds: 500000000\n"
            "  starting_time:\n"
            "    nanoseconds_since_epoch: 1000000000000000001\n"
            "  message_count: 2\n"
            "  topics_with_message_count:\n"
            "    - topic_metadata:\n"
            "        name: /cmd_vel\n"
            "        type: geometry_msgs/msg/Twist\n"
            "        serialization_format: cdr\n"
            "        offered_qos_profiles: \"" +
                qos +
                "\"\n"
                "      message_count: 2\n"
                "    - topic_metadata:\n"
                "        name: /tf_static\n"
                "        type: tf2_msgs/msg/TFMessage\n"
                "        serialization_format: cdr\n"
                "        offered_qos_profiles: \"\"\n"
                "      message_count: 0\n"
                "  compression_format: \"\"\n"
                "  compression_mode: \"\"\n"
                "  relative_file_paths:\n"
                "    - meta_0.db3\n"
                "  files:\n"
                "    - path: meta_0.db3\n"
                "      starting_time:\n"
                "        nanoseconds_since_epoch: 1000000000000000001\n"
                "      duration:\n"
                "        nanoseconds: 500000000\n"
                "      message_count: 2\n");

  // The key sets, level by level, equal Humble's.
  const yaml::Node root = yaml::Parse(ReadFile(dir + "/metadata.yaml"));
  auto keys = [](const yaml::Node& n) {
    std::vector<std::string> out;
    for (const auto& e : n.map) out.push_back(e.first);
    return out;
  };
  ASSERT_EQ(keys(root), std::vector<std::string>{"rosbag2_bagfile_information"});
  const yaml::Node& info = *root.Find("rosbag2_bagfile_information");
  EXPECT_EQ(keys(info), (std::vector<std::string>{
                            "version", "storage_identifier", "duration", "starting_time",
                            "message_count", "topics_with_message_count", "compression_format",
                            "compression_mode", "relative_file_paths", "files"}));
  EXPECT_EQ(keys(*info.Find("duration")), std::vector<std::string>{"nanoseconds"});
  EXPECT_EQ(keys(*info.Find("starting_time")), std::vector<std::string>{"nanoseconds_since_epoch"});
  const yaml::Node& topic = info.Find("topics_with_message_count")->seq.at(0);
  EXPECT_EQ(keys(topic), (std::vector<std::string>{"topic_metadata", "message_count"}));
  EXPECT_EQ(
      keys(*topic.Find("topic_metadata")),
      (std::vector<std::string>{"name", "type", "serialization_format", "offered_qos_profiles"}));
  const yaml::Node& file = info.Find("files")->seq.at(0);
  EXPECT_EQ(keys(file),
            (std::vector<std::string>{"path", "starting_time", "duration", "message_count"}));
  EXPECT_EQ(topic.Find("topic_metadata")->Find("offered_qos_profiles")->scalar,
            OfferedQosProfilesOf(transport::kRos2Default));
}

TEST_F(BagTest, ReadsAVersion4BagAndSeveralFiles) {
  // A bag split in two files (as `ros2 bag record --max-bag-size` makes),
  // written here with two writers and one metadata.yaml by hand.
  const std::string a = Path("part_a");
  const std::string b = Path("part_b");
  for (const auto& [dir, times] : std::vector<std::pair<std::string, std::vector<std::int64_t>>>{
           {a, {10, 30, 50}}, {b, {20, 40}}}) {
    BagWriter w(dir);
    const int id = w.AddTopic({"/cmd_vel", "geometry_msgs/msg/Twist", "cdr", ""});
    for (const std::int64_t t : times) {
      const std::uint8_t byte = static_cast<std::uint8_t>(t);
      w.Write({id, t, &byte, 1});
    }
  }
  const std::string dir = Path("split");
  fs::create_directories(dir);
  fs::rename(a + "/part_a_0.db3", dir + "/split_0.db3");
  fs::rename(b + "/part_b_0.db3", dir + "/split_1.db3");
  WriteFile(dir + "/metadata.yaml",
            "rosbag2_bagfile_information:\n"
            "  version: 4\n"
            "  storage_identifier: sqlite3\n"
            "  relative_file_paths:\n"
            "  - split_0.db3\n"
            "  - split_1.db3  # a comment\n"
            "  duration: {nanoseconds: 40}\n");
  EXPECT_HAS(OpenError(dir), "non-empty flow collections are not supported");
  WriteFile(dir + "/metadata.yaml",
            "rosbag2_bagfile_information:\n"
            "  version: 4\n"
            "  storage_identifier: 'sqlite3'\n"
            "  relative_file_paths:\n"
            "  - split_0.db3\n"
            "  - split_1.db3  # a comment\n"
            "  duration:\n"
            "    nanoseconds: 40\n"
            "  starting_time:\n"
            "    nanoseconds_since_epoch: 10\n"
            "  message_count: 5\n"
            "  topics_with_message_count:\n"
            "    - message_count: 5\n"
            "      topic_metadata:\n"
            "        name: \"/cmd_vel\"\n"
            "        type: geometry_msgs/msg/Twist\n"
            "        serialization_format: cdr\n"
            "        offered_qos_profiles: ''\n"
            "  compression_format: \"\"\n"
            "  compression_mode: \"\"\n");
  BagReader r(dir);
  std::vector<std::int64_t> times;
  std::vector<std::size_t> files;
  BagMessage m;
  while (r.Next(&m)) {
    times.push_back(m.time_ns);
    files.push_back(m.file);
    EXPECT_EQ(m.data, std::vector<std::uint8_t>{static_cast<std::uint8_t>(m.time_ns)});
  }
  EXPECT_EQ(times, (std::vector<std::int64_t>{10, 20, 30, 40, 50}));
  EXPECT_EQ(files, (std::vector<std::size_t>{0, 1, 0, 1, 0}));
}

// ---------------------------------------------------------------- damaged and hostile bags

TEST_F(BagTest, TruncatedDatabase) {
  const std::string dir = SampleBag("truncated");
  const std::string db = dir + "/truncated_0.db3";
  const auto size = fs::file_size(db);
  fs::resize_file(db, size / 2);
  EXPECT_HAS(OpenError(dir),
             db + ": truncated: its header says " + std::to_string(size) + " bytes");
  fs::resize_file(db, 4096 + 10);
  EXPECT_HAS(OpenError(dir), db + ": truncated");
  fs::resize_file(db, 40);
  EXPECT_HAS(OpenError(dir), db + ": not an SQLite database (40 bytes");
  fs::resize_file(db, 0);
  EXPECT_HAS(OpenError(dir), db + ": not an SQLite database (0 bytes");
}

TEST_F(BagTest, GarbageDatabase) {
  const std::string dir = SampleBag("garbage");
  const std::string db = dir + "/garbage_0.db3";
  WriteFile(db, std::string(8192, 'x'));
  EXPECT_HAS(OpenError(dir), db + ": not an SQLite database (no SQLite header)");
  // A valid header over damaged pages: SQLite's own error, named.
  const std::string good = SampleBag("damaged");
  const std::string damaged = good + "/damaged_0.db3";
  std::string bytes = ReadFile(damaged);
  for (std::size_t i = 4096; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7);
  WriteFile(damaged, bytes);
  const std::string error = OpenError(good);
  EXPECT_HAS(error, damaged + ": ");
  EXPECT_HAS(error, "malformed");
}

TEST_F(BagTest, MetadataNamingAMissingFile) {
  const std::string dir = SampleBag("missing");
  const std::string yaml = dir + "/metadata.yaml";
  Edit(yaml, "    - missing_0.db3", "    - missing_7.db3");
  Edit(yaml, "    - path: missing_0.db3", "    - path: missing_7.db3");
  EXPECT_HAS(OpenError(dir),
             yaml + ": relative_file_paths names missing_7.db3, which is not in " + dir);
  fs::remove(yaml);
  EXPECT_HAS(OpenError(dir), yaml + ": missing");
  EXPECT_HAS(OpenError(Path("nothing_here")), "no such bag directory");
  WriteFile(Path("a_file"), "x");
  EXPECT_HAS(OpenError(Path("a_file")), "not a directory");
}

TEST_F(BagTest, MetadataPointingOutOfTheBag) {
  const std::string dir = SampleBag("escape");
  const std::string yaml = dir + "/metadata.yaml";
  Edit(yaml, "    - escape_0.db3", "    - ../bag/bag_0.db3");
  Edit(yaml, "    - path: escape_0.db3", "    - path: ../bag/bag_0.db3");
  SampleBag("bag");
  EXPECT_HAS(OpenError(dir), "names '../bag/bag_0.db3', not a file name in the bag directory");
}

TEST_F(BagTest, MessageOfAnUnknownTopicId) {
  const std::string dir = SampleBag("orphan");
  Sql(dir + "/orphan_0.db3",
      "INSERT INTO messages (timestamp, topic_id, data) VALUES (1700000000000000000, 77, "
      "x'00010000')");
  EXPECT_HAS(OpenError(dir), dir +
                                 "/orphan_0.db3: 1 message of a topic id that the topics table "
                                 "does not have (the first: message id 34, topic id 77)");
}

TEST_F(BagTest, GarbagePayloadIsANamedDecodeError) {
  const std::string dir = Path("payload");
  {
    BagWriter w(dir);
    const int id = w.AddTopic({"/cmd_vel", "geometry_msgs/msg/Twist", "cdr", ""});
    const std::uint8_t garbage[] = {0x00, 0x01, 0x00, 0x00, 0xde, 0xad};
    w.Write({id, 5, garbage, sizeof garbage});
    const std::uint8_t unknown_encoding[] = {0x7f, 0x7f, 0x00, 0x00, 1, 2, 3, 4, 5, 6, 7, 8};
    w.Write({id, 6, unknown_encoding, sizeof unknown_encoding});
  }
  BagReader r(dir);  // the bag itself is sound
  BagMessage m;
  int failures = 0;
  while (r.Next(&m)) {
    std::any decoded;
    std::string error;
    EXPECT_FALSE(DecodeMessage(msgs::MessageType::kTwist, m.data, &decoded, &error));
    EXPECT_FALSE(error.empty());
    EXPECT_FALSE(decoded.has_value());
    ++failures;
  }
  EXPECT_EQ(failures, 2);
  // Oversized for its type: refused before it is deserialised.
  std::vector<std::uint8_t> huge(5 * 1024, 0);
  huge[1] = 1;
  std::any decoded;
  std::string error;
  EXPECT_FALSE(DecodeMessage(msgs::MessageType::kTwist, huge, &decoded, &error));
  EXPECT_HAS(error, "oversized sample (5120 bytes, at most 4096)");
}

TEST_F(BagTest, MetadataThatDisagreesWithTheDatabase) {
  const std::string dir = SampleBag("disagree");
  const std::string yaml = dir + "/metadata.yaml";
  const std::string original = ReadFile(yaml);
  Edit(yaml, "  message_count: 33\n", "  message_count: 34\n");
  EXPECT_HAS(OpenError(dir), yaml + ": message_count is 34; the bag's files hold 33");
  WriteFile(yaml, original);
  Edit(yaml, "      message_count: 3\n", "      message_count: 2\n");
  EXPECT_HAS(OpenError(dir), yaml + ": topic /cmd_vel has message_count 2; the bag's files hold 3");
  WriteFile(yaml, original);
  Edit(yaml, "        type: geometry_msgs/msg/Twist", "        type: std_msgs/msg/String");
  EXPECT_HAS(OpenError(dir), "topic /cmd_vel is geometry_msgs/msg/Twist (cdr); " + yaml +
                                 " says std_msgs/msg/String (cdr)");
  WriteFile(yaml, original);
  Edit(yaml, "        name: /cmd_vel", "        name: /cmd_vel_renamed");
  EXPECT_HAS(OpenError(dir), "topic /cmd_vel (geometry_msgs/msg/Twist) is not in " + yaml);
  WriteFile(yaml, original);
  Edit(yaml, "    nanoseconds_since_epoch: 1700000000000000000\n",
       "    nanoseconds_since_epoch: 1700000000000000001\n");
  EXPECT_HAS(OpenError(dir), yaml + ": starting_time 1700000000000000001 ns");
  WriteFile(yaml, original);
  Edit(yaml, "  version: 5", "  version: 8");
  EXPECT_HAS(OpenError(dir), yaml + ": rosbag2_bagfile_information.version: 8 is not read here");
  WriteFile(yaml, original);
  Edit(yaml, "  storage_identifier: sqlite3", "  storage_identifier: mcap");
  EXPECT_HAS(OpenError(dir), "storage_identifier is 'mcap'; only sqlite3 bags are read");
  WriteFile(yaml, original);
  Edit(yaml, "  compression_format: \"\"", "  compression_format: zstd");
  EXPECT_HAS(OpenError(dir), "compressed (zstd, ); compressed bags are not read");
  WriteFile(yaml, original);
  Edit(yaml, "  message_count: 33\n", "");
  EXPECT_HAS(OpenError(dir), yaml + ": rosbag2_bagfile_information.message_count: missing");
  WriteFile(yaml, original);
  Edit(yaml, "    nanoseconds: 100000010\n", "    nanoseconds: -3\n");
  EXPECT_HAS(
      OpenError(dir),
      yaml + ": rosbag2_bagfile_information.duration.nanoseconds: not a non-negative integer");
  WriteFile(yaml, original);
  Edit(yaml, "      message_count: 33\n", "      message_count: 30\n");
  EXPECT_HAS(OpenError(dir), yaml + ": files[0] (disagree_0.db3) has message_count 30");
}

TEST_F(BagTest, HostileMetadataFiles) {
  const std::string dir = SampleBag("hostile");
  const std::string yaml = dir + "/metadata.yaml";
  WriteFile(yaml, std::string("\x7f"
                              "ELF\x01\x02\x00\x00 binary",
                              16));
  EXPECT_HAS(OpenError(dir), yaml + ": line 1: a NUL byte");
  WriteFile(yaml, "just a string\n");
  EXPECT_HAS(OpenError(dir), yaml + ": not a rosbag2 metadata file");
  WriteFile(yaml, "rosbag2_bagfile_information: &a\n  version: *a\n");
  EXPECT_HAS(OpenError(dir), "anchors, aliases, tags and block scalars are not supported");
  std::string deep = "rosbag2_bagfile_information:\n";
  for (int i = 0; i < 200; ++i) deep += std::string(2 * i + 2, ' ') + "k:\n";
  WriteFile(yaml, deep);
  EXPECT_HAS(OpenError(dir), "nested deeper than 64 levels");
  std::string deep_seq = "rosbag2_bagfile_information:\n  ";
  for (int i = 0; i < 200; ++i) deep_seq += "- ";
  WriteFile(yaml, deep_seq + "x\n");
  EXPECT_HAS(OpenError(dir), "nested deeper than 64 levels");
  WriteFile(yaml, "rosbag2_bagfile_information:\n  version: 5\n  version: 5\n");
  EXPECT_HAS(OpenError(dir), yaml + ": line 3: key 'version' given twice");
  WriteFile(yaml, "rosbag2_bagfile_information:\n  name: \"unterminated\n");
  EXPECT_HAS(OpenError(dir), yaml + ": line 2: unterminated double-quoted string");
  WriteFile(yaml, "rosbag2_bagfile_information:\n\tversion: 5\n");
  EXPECT_HAS(OpenError(dir), yaml + ": line 2: a tab in the indentation");
  WriteFile(yaml, std::string(2048, 'a'));
  ReaderLimits small;
  small.max_metadata_bytes = 1024;
  EXPECT_HAS(OpenError(dir, small), yaml + ": 2048 bytes, more than the 1024");
}

TEST_F(BagTest, HostileDatabases) {
  {
    const std::string dir = SampleBag("text_data");
    Sql(dir + "/text_data_0.db3", "UPDATE messages SET data = 'text' WHERE id = 2");
    EXPECT_HAS(OpenError(dir),
               "message id 2 has topic_id integer, timestamp integer and data text");
  }
  {
    const std::string dir = SampleBag("negative");
    Sql(dir + "/negative_0.db3",
        "UPDATE messages SET timestamp = -9223372036854775808 WHERE id = 5");
    EXPECT_HAS(OpenError(dir), "negative_0.db3: a message of topic id 5 has a negative timestamp");
  }
  {
    const std::string dir = SampleBag("view");
    Sql(dir + "/view_0.db3",
        "DROP INDEX timestamp_idx; ALTER TABLE messages RENAME TO m2; "
        "CREATE VIEW messages AS SELECT * FROM m2");
    EXPECT_HAS(OpenError(dir), "messages is a view, not a table");
  }
  {
    const std::string dir = SampleBag("no_topics");
    Sql(dir + "/no_topics_0.db3", "DROP TABLE topics");
    EXPECT_HAS(OpenError(dir), "no_topics_0.db3: no topics table (not a rosbag2 sqlite3 database)");
  }
  {
    const std::string dir = SampleBag("twice");
    Sql(dir + "/twice_0.db3",
        "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
        "VALUES ('/cmd_vel', 'geometry_msgs/msg/Twist', 'cdr', '')");
    EXPECT_HAS(OpenError(dir), "topic /cmd_vel is in the topics table twice (ids 1 and 12)");
  }
  {
    const std::string dir = SampleBag("big");
    ReaderLimits limits;
    limits.max_message_bytes = 100;
    EXPECT_HAS(OpenError(dir, limits), "big_0.db3: message id 2 on /odom is ");
    limits = {};
    limits.max_name_bytes = 8;
    EXPECT_HAS(OpenError(dir, limits), "a name, type or QoS text over the limit");
    limits = {};
    limits.max_topics = 3;
    EXPECT_HAS(OpenError(dir, limits), "11 topics, more than the 3 read here");
  }
}

// ---------------------------------------------------------------- YAML

TEST(YamlTest, ReadsWhatYamlCppWrites) {
  const yaml::Node n = yaml::Parse(
      "---\n"
      "a: 1\n"
      "b:\n"
      "  - x\n"
      "  - 'it''s'\n"
      "  -\n"
      "    c: \"q\\\"\\n\\u00e9\\x41\"\n"
      "c:\n"
      "- one # comment\n"
      "- - nested\n"
      "d: []\n"
      "e: {}\n"
      "f: ~\n"
      "g: \"\"\n"
      "h: http://host:80/p\n");
  ASSERT_EQ(n.kind, yaml::Node::Kind::kMap);
  EXPECT_EQ(n.Find("a")->scalar, "1");
  const yaml::Node& b = *n.Find("b");
  ASSERT_EQ(b.seq.size(), 3u);
  EXPECT_EQ(b.seq[1].scalar, "it's");
  EXPECT_EQ(b.seq[2].Find("c")->scalar,
            "q\"\n\xc3\xa9"
            "A");
  EXPECT_EQ(n.Find("c")->seq[0].scalar, "one");
  EXPECT_EQ(n.Find("c")->seq[1].seq[0].scalar, "nested");
  EXPECT_EQ(n.Find("d")->kind, yaml::Node::Kind::kSeq);
  EXPECT_EQ(n.Find("e")->kind, yaml::Node::Kind::kMap);
  EXPECT_EQ(n.Find("f")->kind, yaml::Node::Kind::kNull);
  EXPECT_TRUE(n.Find("g")->quoted);
  EXPECT_EQ(n.Find("h")->scalar, "http://host:80/p");
  EXPECT_EQ(yaml::Parse("").kind, yaml::Node::Kind::kNull);
}

TEST(YamlTest, ScalarsReadBackTheSame) {
  for (const std::string s : {"/cmd_vel",
                              "geometry_msgs/msg/Twist",
                              "",
                              "a b",
                              " lead",
                              "- x",
                              "x: y",
                              "a #b",
                              "5",
                              "1e3",
                              "true",
                              "null",
                              "~",
                              "line\nbreak",
                              "quote\"",
                              "back\\slash",
                              "tab\t",
                              "é",
                              "2024_run_0.db3",
                              "bag_0.db3"}) {
    const yaml::Node n = yaml::Parse("k: " + yaml::Scalar(s) + "\n");
    ASSERT_NE(n.Find("k"), nullptr) << s;
    EXPECT_EQ(n.Find("k")->scalar, s) << yaml::Scalar(s);
    EXPECT_EQ(n.Find("k")->kind, yaml::Node::Kind::kScalar) << s;
  }
  EXPECT_EQ(yaml::Scalar("/cmd_vel"), "/cmd_vel");
  EXPECT_EQ(yaml::Scalar(""), "\"\"");
  EXPECT_EQ(yaml::Scalar("a\nb"), "\"a\\nb\"");
}

TEST(YamlTest, RefusesWhatItDoesNotRead) {
  for (const auto& [text, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"a: |\n  block\n", "block scalars"},
           {"a: [1, 2]\n", "non-empty flow collections"},
           {"a: b\n  c: d\n", "multi-line values"},
           {"a:\n  - x\n  y: z\n", "expected"},
           {"a: \"\\q\"\n", "unknown escape"},
           {"a: 1\n---\nb: 2\n", "more than one document"},
           {"- a\nb: c\n", "unexpected"},
           {"a: 'x' y\n", "unexpected text after a quoted string"},
       }) {
    try {
      yaml::Parse(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const yaml::YamlError& e) {
      EXPECT_HAS(e.what(), fragment);
    }
  }
  yaml::Limits limits;
  limits.max_nodes = 10;
  std::string many;
  for (int i = 0; i < 20; ++i) many += "- " + std::to_string(i) + "\n";
  EXPECT_THROW(yaml::Parse(many, limits), yaml::YamlError);
}

// ---------------------------------------------------------------- codec and topics

/// A default T through encode, decode and the text and CSV forms; false if
/// a reader refuses the default message (a plan needs one control).
template <class T>
bool CheckDefault(const std::string& ros_name) {
  const msgs::MessageType type = msgs::MessageTypeOf<T>::kValue;
  const std::any message = T{};
  const std::vector<std::uint8_t> data = EncodeMessage(type, message);
  EXPECT_EQ(data, transport::EncodeDefaultFastDdsSample(type)) << ros_name;
  EXPECT_EQ(RosTypeName(type), ros_name);
  msgs::MessageType found{};
  EXPECT_TRUE(MessageTypeFromRosName(ros_name, &found));
  EXPECT_EQ(found, type);
  std::any back;
  std::string error;
  if (!DecodeMessage(type, data, &back, &error)) {
    EXPECT_FALSE(error.empty());
    return false;
  }
  EXPECT_NE(std::any_cast<T>(&back), nullptr) << ros_name;
  EXPECT_EQ(EncodeMessage(type, back), data) << ros_name;
  EXPECT_NE(Describe(type, back), "?") << ros_name;
  const CsvFormat csv(type);
  const std::vector<std::string> rows = csv.Rows(7, &back, data.size());
  EXPECT_FALSE(rows.empty());
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  for (const std::string& row : rows) EXPECT_EQ(commas(row), commas(csv.Header())) << ros_name;
  return true;
}

TEST(CodecTest, EveryTypeEncodesAndDecodes) {
  std::vector<std::string> refused;
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  if (!CheckDefault<msgs::domain>(#pkg "/msg/" #wire)) refused.push_back(#wire);
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  EXPECT_EQ(refused, (std::vector<std::string>{"Plan"}));
  // Every sample message (one per topic type) goes through all of it.
  for (const samples::SampleMessage& m : samples::SampleMessages(2, 0, 1)) {
    const msgs::MessageType type = samples::SampleTopics()[m.topic].type;
    const CsvFormat csv(type);
    const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
    for (const std::string& row : csv.Rows(1, &m.message, m.data.size())) {
      EXPECT_EQ(commas(row), commas(csv.Header())) << RosTypeName(type) << ": " << row;
    }
    EXPECT_NE(Describe(type, m.message), "?");
  }
  EXPECT_THROW(EncodeMessage(msgs::MessageType::kTwist, std::any(msgs::Odometry{})),
               std::invalid_argument);
  msgs::MessageType type{};
  EXPECT_FALSE(MessageTypeFromRosName("std_msgs/msg/String", &type));
}

TEST(CodecTest, TextAndCsvForms) {
  msgs::Twist t;
  t.linear = {0.5, 0, 0};
  t.angular = {0, 0, -0.25};
  EXPECT_EQ(Describe(msgs::MessageType::kTwist, t), "linear (0.5, 0, 0) angular (0, 0, -0.25)");
  const CsvFormat twist(msgs::MessageType::kTwist);
  EXPECT_EQ(twist.Header(), "time_ns,linear_x,linear_y,linear_z,angular_x,angular_y,angular_z");
  const std::any any_t = t;
  EXPECT_EQ(twist.Rows(12, &any_t, 52), std::vector<std::string>{"12,0.5,0,0,0,0,-0.25"});
  msgs::AgentBeliefs b;
  b.header = {1'000'000'000, "map"};
  b.agents.resize(2);
  b.agents[1].id = 4;
  b.agents[1].position = {0.1, 0.2};
  const CsvFormat beliefs(msgs::MessageType::kAgentBeliefs);
  const std::any any_b = b;
  const auto rows = beliefs.Rows(5, &any_b, 0);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1], "5,1000000000,map,0,2,4,0.1,0.2,0,0,1,0,1,0");
  b.agents.clear();
  const std::any none = b;
  EXPECT_EQ(beliefs.Rows(5, &none, 0), std::vector<std::string>{"5,1000000000,map,0,0,,,,,,,,,"});
  msgs::PlannerStatus s;
  s.reason = "a, \"b\"";
  const std::any any_s = s;
  EXPECT_EQ(CsvFormat(msgs::MessageType::kPlannerStatus).Rows(1, &any_s, 0).at(0),
            "1,0,,0,WAITING,\"a, \"\"b\"\"\",0,0,0,0,0,0,0,0");
  EXPECT_EQ(CsvFormat(msgs::MessageType::kMarkerArray).Header(), "time_ns,bytes");
  EXPECT_EQ(FormatTime(1'700'000'000'000'000'123), "1700000000.000000123");
  EXPECT_EQ(FormatTime(-5), "-0.000000005");
}

TEST(TopicsTest, TopicLists) {
  const std::vector<TopicSpec> specs =
      ParseTopicList("/cmd_vel,odom,/tf_static,/my/twist:geometry_msgs/msg/Twist", "--topics");
  ASSERT_EQ(specs.size(), 4u);
  EXPECT_EQ(specs[1].name, "/odom");
  EXPECT_EQ(specs[1].type, msgs::MessageType::kOdometry);
  EXPECT_EQ(specs[2].qos.durability, transport::Durability::kTransientLocal);
  EXPECT_EQ(specs[2].qos.depth, 100);
  EXPECT_EQ(specs[3].type, msgs::MessageType::kTwist);
  EXPECT_EQ(specs[3].qos.depth, 10);
  for (const auto& [text, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"/nope", "/nope is not one of the project's topics; give its type"},
           {"/x:std_msgs/msg/String", "unknown type 'std_msgs/msg/String'"},
           {"/odom:geometry_msgs/msg/Twist", "/odom is nav_msgs/msg/Odometry, not"},
           {"/cmd_vel,,/odom", "an empty topic"},
           {"/cmd_vel,cmd_vel", "/cmd_vel listed twice"},
           {"/a//b:geometry_msgs/msg/Twist", "an empty part"},
           {"/a b:geometry_msgs/msg/Twist", "the character ' '"},
           {"/1a:geometry_msgs/msg/Twist", "starts with a digit"},
           {"/a/:geometry_msgs/msg/Twist", "ends with '/'"},
       }) {
    try {
      ParseTopicList(text, "--topics");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const tools::UsageError& e) {
      EXPECT_HAS(e.what(), fragment);
    }
  }
  // Every project topic is on the wire as rt/<name> with a reliable reader.
  for (const TopicSpec& t : ProjectTopics()) {
    EXPECT_EQ(t.qos.reliability, transport::Reliability::kReliable) << t.name;
    EXPECT_EQ(transport::RosTopic(t.name), "rt/" + t.name.substr(1));
  }
}

}  // namespace
}  // namespace sigmaplan::bag
