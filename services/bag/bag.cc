#include "services/bag/bag.h"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "services/bag/yaml.h"

namespace sigmaplan::bag {
namespace {

namespace fs = std::filesystem;

// ---- The sqlite3 storage of ROS 2 Humble ----
//
// rosbag2_storage_default_plugins' SqliteStorage::initialize() creates these
// tables and the index with exactly this SQL (SQLite keeps the text in
// sqlite_master, so a reader can compare it), then writes one schema row:
// schema_version 3 and $ROS_DISTRO. The metadata table stays empty in
// Humble. Messages go in with one INSERT each, inside a transaction per
// batch; the writer's pragmas are journal_mode=MEMORY and synchronous=OFF
// (its default, write-optimised preset).
constexpr const char* kCreateStatements[] = {
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);",
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
    "metadata TEXT NOT NULL);",
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
};
constexpr const char* kInsertSchema =
    "INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)";
constexpr const char* kInsertTopic =
    "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
    "VALUES (?, ?, ?, ?)";
constexpr const char* kInsertMessage =
    "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);";

/// A prepared statement, finalised on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& what) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string error = sqlite3_errmsg(db);
      sqlite3_finalize(stmt_);
      stmt_ = nullptr;
      throw BagError(what + ": " + error);
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  sqlite3_stmt* get() const { return stmt_; }
  /// True for a row, false when done; BagError (`what`) otherwise.
  bool Step(const std::string& what) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw BagError(what + ": " + sqlite3_errmsg(db_) + Hint(rc));
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  static std::string Hint(int rc) {
    switch (rc & 0xFF) {
      case SQLITE_CORRUPT:
      case SQLITE_NOTADB:
        return " (the file is damaged)";
      case SQLITE_BUSY:
      case SQLITE_LOCKED:
        return " (another process holds the database; is it still being recorded?)";
      default:
        return "";
    }
  }

  std::int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  std::string Text(int column) const {
    const auto* text = sqlite3_column_text(stmt_, column);
    const int bytes = sqlite3_column_bytes(stmt_, column);
    return text == nullptr
               ? std::string()
               : std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(bytes));
  }
  int Type(int column) const { return sqlite3_column_type(stmt_, column); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_{nullptr};
};

void Exec(sqlite3* db, const std::string& sql, const std::string& what) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : sqlite3_errmsg(db);
    sqlite3_free(error);
    throw BagError(what + ": " + message);
  }
}

void BindText(sqlite3_stmt* stmt, int index, const std::string& text) {
  sqlite3_bind_text64(stmt, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

// ---- Numbers and YAML values ----

template <typename T>
bool ParseWhole(const std::string& text, T* out) {
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && ptr == text.data() + text.size();
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads the values of a parsed YAML document, with errors that name the
/// file and the key path.
class Fields {
 public:
  explicit Fields(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw BagError(file_ + ": " + path + ": " + what);
  }

  const yaml::Node& Get(const yaml::Node& map, const std::string& path,
                        const std::string& key) const {
    if (map.kind != yaml::Node::Kind::kMap) Fail(path, "not a mapping");
    const yaml::Node* node = map.Find(key);
    if (node == nullptr) Fail(Join(path, key), "missing");
    return *node;
  }
  bool Has(const yaml::Node& map, const std::string& key) const { return map.Find(key) != nullptr; }

  std::string String(const yaml::Node& node, const std::string& path) const {
    if (node.kind == yaml::Node::Kind::kNull) return "";
    if (node.kind != yaml::Node::Kind::kScalar) Fail(path, "not a string");
    return node.scalar;
  }
  std::uint64_t Uint(const yaml::Node& node, const std::string& path) const {
    std::uint64_t v = 0;
    if (node.kind != yaml::Node::Kind::kScalar || !ParseWhole(node.scalar, &v)) {
      Fail(path, "not a non-negative integer: '" + node.scalar + "'");
    }
    return v;
  }
  std::int64_t Int64(const yaml::Node& node, const std::string& path) const {
    const std::uint64_t v = Uint(node, path);
    if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      Fail(path, "larger than 2^63 - 1: " + node.scalar);
    }
    return static_cast<std::int64_t>(v);
  }
  int SmallInt(const yaml::Node& node, const std::string& path) const {
    std::int64_t v = 0;
    if (node.kind != yaml::Node::Kind::kScalar || !ParseWhole(node.scalar, &v) ||
        v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      Fail(path, "not an integer: '" + node.scalar + "'");
    }
    return static_cast<int>(v);
  }
  bool Bool(const yaml::Node& node, const std::string& path) const {
    if (node.kind == yaml::Node::Kind::kScalar) {
      if (node.scalar == "true" || node.scalar == "True" || node.scalar == "TRUE") return true;
      if (node.scalar == "false" || node.scalar == "False" || node.scalar == "FALSE") return false;
    }
    Fail(path, "not true or false: '" + node.scalar + "'");
  }
  const std::vector<yaml::Node>& Seq(const yaml::Node& node, const std::string& path) const {
    if (node.kind != yaml::Node::Kind::kSeq) Fail(path, "not a sequence");
    return node.seq;
  }

 private:
  std::string file_;
};

yaml::Node ParseYaml(const std::string& text, const std::string& file, std::size_t max_bytes) {
  yaml::Limits limits;
  limits.max_bytes = max_bytes;
  try {
    return yaml::Parse(text, limits);
  } catch (const yaml::YamlError& e) {
    throw BagError(file + ": " + e.what());
  }
}

RmwTime ParseTime(const Fields& f, const yaml::Node& node, const std::string& path) {
  return {f.Uint(f.Get(node, path, "sec"), path + ".sec"),
          f.Uint(f.Get(node, path, "nsec"), path + ".nsec")};
}

void AppendTime(const char* key, const RmwTime& t, std::string* out) {
  *out += std::string("  ") + key + ":\n    sec: " + std::to_string(t.sec) +
          "\n    nsec: " + std::to_string(t.nsec) + "\n";
}

// ---- Files ----

std::string ReadSmallFile(const fs::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw BagError(path.string() + ": cannot read: " + ec.message());
  if (size > max_bytes) {
    throw BagError(path.string() + ": " + std::to_string(size) + " bytes, more than the " +
                   std::to_string(max_bytes) + " a bag's metadata may have");
  }
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(size))) {
    throw BagError(path.string() + ": cannot read");
  }
  return text;
}

std::uint32_t BigEndian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

/// The SQLite file header (sqlite.org/fileformat.html, "The Database
/// Header"): the magic string, the page size, and the database size in
/// pages, which SQLite keeps valid whenever "version-valid-for" equals the
/// change counter. Catches a truncated file before SQLite reads garbage.
void CheckSqliteHeader(const fs::path& path) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) throw BagError(path.string() + ": cannot read: " + ec.message());
  unsigned char header[100] = {};
  if (size < sizeof header) {
    throw BagError(path.string() + ": not an SQLite database (" + std::to_string(size) +
                   " bytes, shorter than its 100-byte header)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) {
    throw BagError(path.string() + ": cannot read its header");
  }
  if (std::memcmp(header, "SQLite format 3", 16) != 0) {
    throw BagError(path.string() + ": not an SQLite database (no SQLite header)");
  }
  std::uint32_t page_size = BigEndian(header + 16, 2);
  if (page_size == 1) page_size = 65536;
  if (page_size < 512 || page_size > 65536 || (page_size & (page_size - 1)) != 0) {
    throw BagError(path.string() + ": damaged SQLite header (page size " +
                   std::to_string(page_size) + ")");
  }
  const std::uint32_t change_counter = BigEndian(header + 24, 4);
  const std::uint32_t pages = BigEndian(header + 28, 4);
  const std::uint32_t valid_for = BigEndian(header + 92, 4);
  if (pages != 0 && valid_for == change_counter) {
    const std::uint64_t expected = static_cast<std::uint64_t>(pages) * page_size;
    if (size < expected) {
      throw BagError(path.string() + ": truncated: its header says " + std::to_string(expected) +
                     " bytes (" + std::to_string(pages) + " pages of " + std::to_string(page_size) +
                     "), the file has " + std::to_string(size));
    }
  }
  if (size % page_size != 0) {
    throw BagError(path.string() + ": truncated: " + std::to_string(size) +
                   " bytes is not a whole number of " + std::to_string(page_size) + "-byte pages");
  }
}

/// A bag's file name: plain, inside the bag directory.
bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name.find('\0') == std::string::npos;
}

}  // namespace

// ---- QoS profiles ----

std::string OfferedQosProfiles(const std::vector<QosProfile>& profiles) {
  std::string out;
  for (const QosProfile& p : profiles) {
    if (!out.empty()) out += "\n";
    out += "- history: " + std::to_string(p.history) + "\n";
    out += "  depth: " + std::to_string(p.depth) + "\n";
    out += "  reliability: " + std::to_string(p.reliability) + "\n";
    out += "  durability: " + std::to_string(p.durability) + "\n";
    AppendTime("deadline", p.deadline, &out);
    AppendTime("lifespan", p.lifespan, &out);
    out += "  liveliness: " + std::to_string(p.liveliness) + "\n";
    AppendTime("liveliness_lease_duration", p.liveliness_lease_duration, &out);
    out += std::string("  avoid_ros_namespace_conventions: ") +
           (p.avoid_ros_namespace_conventions ? "true" : "false");
  }
  return out;
}

std::vector<QosProfile> ParseOfferedQosProfiles(const std::string& text) {
  const std::string file = "offered_qos_profiles";
  const yaml::Node root = ParseYaml(text, file, 1u << 20);
  std::vector<QosProfile> out;
  if (root.kind == yaml::Node::Kind::kNull) return out;
  const Fields f(file);
  const auto& items = f.Seq(root, "profiles");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const yaml::Node& item = items[i];
    const std::string path = "[" + std::to_string(i) + "]";
    QosProfile p;
    p.history = f.SmallInt(f.Get(item, path, "history"), path + ".history");
    p.depth = f.SmallInt(f.Get(item, path, "depth"), path + ".depth");
    p.reliability = f.SmallInt(f.Get(item, path, "reliability"), path + ".reliability");
    p.durability = f.SmallInt(f.Get(item, path, "durability"), path + ".durability");
    if (f.Has(item, "deadline")) {
      p.deadline = ParseTime(f, f.Get(item, path, "deadline"), path + ".deadline");
    }
    if (f.Has(item, "lifespan")) {
      p.lifespan = ParseTime(f, f.Get(item, path, "lifespan"), path + ".lifespan");
    }
    if (f.Has(item, "liveliness")) {
      p.liveliness = f.SmallInt(f.Get(item, path, "liveliness"), path + ".liveliness");
    }
    if (f.Has(item, "liveliness_lease_duration")) {
      p.liveliness_lease_duration = ParseTime(f, f.Get(item, path, "liveliness_lease_duration"),
                                              path + ".liveliness_lease_duration");
    }
    if (f.Has(item, "avoid_ros_namespace_conventions")) {
      p.avoid_ros_namespace_conventions =
          f.Bool(f.Get(item, path, "avoid_ros_namespace_conventions"),
                 path + ".avoid_ros_namespace_conventions");
    }
    out.push_back(p);
  }
  return out;
}

// ---- metadata.yaml ----
//
// rosbag2_storage's metadata_io.cpp (YAML::convert<BagMetadata> and the
// structs below it) writes these keys in this order under
// rosbag2_bagfile_information; durations as {nanoseconds}, times as
// {nanoseconds_since_epoch}. yaml-cpp's emitter indents by two, a block
// sequence under a key by two more, and writes [] for an empty one.

std::string MetadataYaml(const BagMetadata& m) {
  std::ostringstream os;
  os << "rosbag2_bagfile_information:\n";
  os << "  version: " << m.version << "\n";
  os << "  storage_identifier: " << yaml::Scalar(m.storage_identifier) << "\n";
  os << "  duration:\n    nanoseconds: " << m.duration_ns << "\n";
  os << "  starting_time:\n    nanoseconds_since_epoch: " << m.starting_time_ns << "\n";
  os << "  message_count: " << m.message_count << "\n";
  os << "  topics_with_message_count:" << (m.topics.empty() ? " []" : "") << "\n";
  for (const TopicCount& t : m.topics) {
    os << "    - topic_metadata:\n";
    os << "        name: " << yaml::Scalar(t.topic.name) << "\n";
    os << "        type: " << yaml::Scalar(t.topic.type) << "\n";
    os << "        serialization_format: " << yaml::Scalar(t.topic.serialization_format) << "\n";
    os << "        offered_qos_profiles: " << yaml::Scalar(t.topic.offered_qos_profiles) << "\n";
    os << "      message_count: " << t.message_count << "\n";
  }
  os << "  compression_format: " << yaml::Scalar(m.compression_format) << "\n";
  os << "  compression_mode: " << yaml::Scalar(m.compression_mode) << "\n";
  os << "  relative_file_paths:" << (m.relative_file_paths.empty() ? " []" : "") << "\n";
  for (const std::string& path : m.relative_file_paths) {
    os << "    - " << yaml::Scalar(path) << "\n";
  }
  os << "  files:" << (m.files.empty() ? " []" : "") << "\n";
  for (const FileInfo& f : m.files) {
    os << "    - path: " << yaml::Scalar(f.path) << "\n";
    os << "      starting_time:\n        nanoseconds_since_epoch: " << f.starting_time_ns << "\n";
    os << "      duration:\n        nanoseconds: " << f.duration_ns << "\n";
    os << "      message_count: " << f.message_count << "\n";
  }
  return os.str();
}

BagMetadata ParseMetadataYaml(const std::string& text, const std::string& file) {
  const yaml::Node root = ParseYaml(text, file, std::numeric_limits<std::size_t>::max());
  const Fields f(file);
  if (root.kind != yaml::Node::Kind::kMap) {
    throw BagError(file + ": not a rosbag2 metadata file (no rosbag2_bagfile_information)");
  }
  const std::string top = "rosbag2_bagfile_information";
  if (!f.Has(root, top)) {
    throw BagError(file + ": not a rosbag2 metadata file (no rosbag2_bagfile_information)");
  }
  const yaml::Node& info = f.Get(root, "", top);
  BagMetadata m;
  m.version = f.SmallInt(f.Get(info, top, "version"), top + ".version");
  if (m.version != 4 && m.version != 5) {
    throw BagError(file + ": " + top + ".version: " + std::to_string(m.version) +
                   " is not read here (ROS 2 Humble writes version 5; versions 4 and 5 are read)");
  }
  m.storage_identifier =
      f.String(f.Get(info, top, "storage_identifier"), top + ".storage_identifier");
  const std::string duration = top + ".duration";
  m.duration_ns = f.Int64(f.Get(f.Get(info, top, "duration"), duration, "nanoseconds"),
                          duration + ".nanoseconds");
  const std::string start = top + ".starting_time";
  m.starting_time_ns =
      f.Int64(f.Get(f.Get(info, top, "starting_time"), start, "nanoseconds_since_epoch"),
              start + ".nanoseconds_since_epoch");
  m.message_count = f.Uint(f.Get(info, top, "message_count"), top + ".message_count");
  const std::string topics = top + ".topics_with_message_count";
  const auto& items = f.Seq(f.Get(info, top, "topics_with_message_count"), topics);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = topics + "[" + std::to_string(i) + "]";
    const std::string meta = path + ".topic_metadata";
    const yaml::Node& tm = f.Get(items[i], path, "topic_metadata");
    TopicCount t;
    t.topic.name = f.String(f.Get(tm, meta, "name"), meta + ".name");
    t.topic.type = f.String(f.Get(tm, meta, "type"), meta + ".type");
    t.topic.serialization_format =
        f.String(f.Get(tm, meta, "serialization_format"), meta + ".serialization_format");
    t.topic.offered_qos_profiles =
        f.String(f.Get(tm, meta, "offered_qos_profiles"), meta + ".offered_qos_profiles");
    t.message_count = f.Uint(f.Get(items[i], path, "message_count"), path + ".message_count");
    if (t.topic.name.empty()) f.Fail(meta + ".name", "empty");
    for (const TopicCount& other : m.topics) {
      if (other.topic.name == t.topic.name) f.Fail(meta + ".name", t.topic.name + " listed twice");
    }
    m.topics.push_back(std::move(t));
  }
  m.compression_format =
      f.String(f.Get(info, top, "compression_format"), top + ".compression_format");
  m.compression_mode = f.String(f.Get(info, top, "compression_mode"), top + ".compression_mode");
  const std::string paths = top + ".relative_file_paths";
  for (const yaml::Node& p : f.Seq(f.Get(info, top, "relative_file_paths"), paths)) {
    m.relative_file_paths.push_back(f.String(p, paths));
  }
  if (m.version >= 5) {
    const std::string files = top + ".files";
    const auto& entries = f.Seq(f.Get(info, top, "files"), files);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::string path = files + "[" + std::to_string(i) + "]";
      FileInfo fi;
      fi.path = f.String(f.Get(entries[i], path, "path"), path + ".path");
      const std::string st = path + ".starting_time";
      fi.starting_time_ns =
          f.Int64(f.Get(f.Get(entries[i], path, "starting_time"), st, "nanoseconds_since_epoch"),
                  st + ".nanoseconds_since_epoch");
      const std::string du = path + ".duration";
      fi.duration_ns = f.Int64(f.Get(f.Get(entries[i], path, "duration"), du, "nanoseconds"),
                               du + ".nanoseconds");
      fi.message_count = f.Uint(f.Get(entries[i], path, "message_count"), path + ".message_count");
      m.files.push_back(std::move(fi));
    }
  }
  return m;
}

// ---- BagWriter ----

struct BagWriter::Db {
  sqlite3* db{nullptr};
  std::unique_ptr<Statement> insert_topic;
  std::unique_ptr<Statement> insert_message;
  ~Db() {
    insert_topic.reset();
    insert_message.reset();
    if (db != nullptr) sqlite3_close_v2(db);
  }
};

BagWriter::BagWriter(const std::string& directory) : db_(std::make_unique<Db>()) {
  fs::path dir(directory);
  if (directory.empty()) throw BagError("a bag needs a directory name");
  if (!dir.has_filename()) dir = dir.parent_path();
  const std::string name = dir.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw BagError(directory + ": cannot name a bag after this path");
  }
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    throw BagError(directory + ": already exists (a bag is written into a new directory)");
  }
  if (!fs::create_directories(dir, ec) || ec) {
    throw BagError(directory + ": cannot create the bag directory" +
                   (ec ? ": " + ec.message() : std::string()));
  }
  directory_ = dir.string();
  db_file_ = name + "_0.db3";
  db_path_ = (dir / db_file_).string();
  if (sqlite3_open_v2(db_path_.c_str(), &db_->db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string error = db_->db != nullptr ? sqlite3_errmsg(db_->db) : "out of memory";
    throw BagError(db_path_ + ": cannot create: " + error);
  }
  sqlite3_extended_result_codes(db_->db, 1);
  const std::string what = db_path_ + ": cannot set up the database";
  Exec(db_->db, "PRAGMA journal_mode=MEMORY;", what);
  Exec(db_->db, "PRAGMA synchronous=OFF;", what);
  for (const char* sql : kCreateStatements) Exec(db_->db, sql, what);
  Statement schema(db_->db, kInsertSchema, what);
  sqlite3_bind_int(schema.get(), 1, kDbSchemaVersion);
  BindText(schema.get(), 2, kRosDistro);
  schema.Step(what);
  db_->insert_topic = std::make_unique<Statement>(db_->db, kInsertTopic, what);
  db_->insert_message = std::make_unique<Statement>(db_->db, kInsertMessage, what);
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (...) {
  }
}

int BagWriter::AddTopic(const TopicInfo& topic) {
  if (closed_) throw BagError(db_path_ + ": the bag is closed");
  if (topic.name.empty()) throw BagError(db_path_ + ": a topic needs a name");
  if (topic.type.empty()) throw BagError(db_path_ + ": topic " + topic.name + " needs a type");
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].topic.name != topic.name) continue;
    if (topics_[i].topic.type != topic.type ||
        topics_[i].topic.serialization_format != topic.serialization_format) {
      throw BagError(db_path_ + ": topic " + topic.name + " is already in the bag as " +
                     topics_[i].topic.type + ", not " + topic.type);
    }
    return static_cast<int>(i + 1);
  }
  Statement& insert = *db_->insert_topic;
  const std::string what = db_path_ + ": cannot add topic " + topic.name;
  BindText(insert.get(), 1, topic.name);
  BindText(insert.get(), 2, topic.type);
  BindText(insert.get(), 3, topic.serialization_format);
  BindText(insert.get(), 4, topic.offered_qos_profiles);
  try {
    insert.Step(what);
  } catch (...) {
    insert.Reset();
    throw;
  }
  insert.Reset();
  const std::int64_t id = sqlite3_last_insert_rowid(db_->db);
  if (id != static_cast<std::int64_t>(topics_.size()) + 1) {
    throw BagError(what + ": unexpected topic id " + std::to_string(id));
  }
  topics_.push_back({topic, 0});
  return static_cast<int>(id);
}

void BagWriter::WriteLocked(const Message& message) {
  if (message.topic_id < 1 || message.topic_id > static_cast<int>(topics_.size())) {
    throw BagError(db_path_ + ": no topic with id " + std::to_string(message.topic_id));
  }
  const std::string& name = topics_[static_cast<std::size_t>(message.topic_id - 1)].topic.name;
  if (message.time_ns < 0) {
    throw BagError(db_path_ + ": a message on " + name + " with a negative time (" +
                   std::to_string(message.time_ns) + " ns)");
  }
  Statement& insert = *db_->insert_message;
  sqlite3_bind_int64(insert.get(), 1, message.time_ns);
  sqlite3_bind_int(insert.get(), 2, message.topic_id);
  // A non-null pointer: an empty message is an empty BLOB, not NULL.
  static const std::uint8_t kEmpty = 0;
  sqlite3_bind_blob64(insert.get(), 3, message.size > 0 ? message.data : &kEmpty, message.size,
                      SQLITE_STATIC);
  try {
    insert.Step(db_path_ + ": cannot write a message on " + name);
  } catch (...) {
    insert.Reset();
    throw;
  }
  insert.Reset();
}

void BagWriter::Write(const Message& message) { Write(std::vector<Message>{message}); }

void BagWriter::Write(const std::vector<Message>& messages) {
  if (closed_) throw BagError(db_path_ + ": the bag is closed");
  if (messages.empty()) return;
  const std::string what = db_path_ + ": cannot write";
  Exec(db_->db, "BEGIN TRANSACTION;", what);
  try {
    for (const Message& m : messages) WriteLocked(m);
    Exec(db_->db, "COMMIT;", what);
  } catch (...) {
    sqlite3_exec(db_->db, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
  for (const Message& m : messages) {
    if (count_ == 0) {
      first_ns_ = last_ns_ = m.time_ns;
    } else {
      first_ns_ = std::min(first_ns_, m.time_ns);
      last_ns_ = std::max(last_ns_, m.time_ns);
    }
    ++count_;
    ++topics_[static_cast<std::size_t>(m.topic_id - 1)].message_count;
  }
}

BagMetadata BagWriter::Metadata() const {
  BagMetadata m;
  m.starting_time_ns = count_ > 0 ? first_ns_ : std::numeric_limits<std::int64_t>::max();
  m.duration_ns = count_ > 0 ? last_ns_ - first_ns_ : 0;
  m.message_count = count_;
  m.topics = topics_;
  m.relative_file_paths = {db_file_};
  m.files = {{db_file_, m.starting_time_ns, m.duration_ns, count_}};
  return m;
}

void BagWriter::Close() {
  if (closed_) return;
  closed_ = true;
  db_->insert_topic.reset();
  db_->insert_message.reset();
  const int rc = sqlite3_close(db_->db);
  if (rc != SQLITE_OK) {
    const std::string error = sqlite3_errmsg(db_->db);
    sqlite3_close_v2(db_->db);
    db_->db = nullptr;
    throw BagError(db_path_ + ": cannot close: " + error);
  }
  db_->db = nullptr;
  const fs::path metadata = fs::path(directory_) / kMetadataFile;
  const fs::path partial = fs::path(directory_) / (std::string(kMetadataFile) + ".partial");
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << MetadataYaml(Metadata());
    out.flush();
    if (!out) throw BagError(partial.string() + ": cannot write");
  }
  std::error_code ec;
  fs::rename(partial, metadata, ec);
  if (ec) throw BagError(metadata.string() + ": cannot write: " + ec.message());
}

// ---- BagReader ----

struct BagReader::File {
  std::string path;
  /// The topic index of a topics table id (checked when the bag was opened;
  /// a file changed since then is an error, not a crash).
  std::size_t TopicOf(std::int64_t topic_id) const {
    const auto it = topic_of_id.find(topic_id);
    if (it == topic_of_id.end()) {
      throw BagError(path + ": a message of topic id " + std::to_string(topic_id) +
                     ", which its topics table does not have (the file changed while read?)");
    }
    return it->second;
  }
  sqlite3* db{nullptr};
  std::map<std::int64_t, std::size_t> topic_of_id;  ///< topics table id -> topic index
  std::unique_ptr<Statement> rows;
  bool has_row{false};
  std::int64_t id{0};
  std::int64_t time_ns{0};
  std::size_t topic{0};

  ~File() {
    rows.reset();
    if (db != nullptr) sqlite3_close_v2(db);
  }
};

namespace {

struct DbTopic {
  std::int64_t id{0};
  TopicInfo info;
};

struct TopicStats {
  std::uint64_t count{0};
  std::int64_t first{0};
  std::int64_t last{0};
};

std::string TypeName(int type) {
  switch (type) {
    case SQLITE_INTEGER:
      return "integer";
    case SQLITE_FLOAT:
      return "real";
    case SQLITE_TEXT:
      return "text";
    case SQLITE_BLOB:
      return "blob";
    default:
      return "null";
  }
}

/// The tables a bag's database must have, with the columns read here.
void CheckTables(sqlite3* db, const std::string& path, bool* has_qos) {
  const std::string what = path + ": cannot read its tables";
  std::map<std::string, std::string> kinds;
  {
    Statement s(db, "SELECT name, type FROM sqlite_master WHERE name IN ('topics', 'messages')",
                what);
    while (s.Step(what)) kinds[s.Text(0)] = s.Text(1);
  }
  for (const char* table : {"topics", "messages"}) {
    if (kinds.count(table) == 0) {
      throw BagError(path + ": no " + table + " table (not a rosbag2 sqlite3 database)");
    }
    if (kinds[table] != "table") {
      throw BagError(path + ": " + table + " is a " + kinds[table] + ", not a table");
    }
  }
  auto columns = [&](const std::string& table) {
    std::set<std::string> names;
    Statement s(db, "PRAGMA table_info(" + table + ")", what);
    while (s.Step(what)) names.insert(s.Text(1));
    return names;
  };
  const std::set<std::string> topics = columns("topics");
  for (const char* c : {"id", "name", "type", "serialization_format"}) {
    if (topics.count(c) == 0) throw BagError(path + ": the topics table has no column " + c);
  }
  *has_qos = topics.count("offered_qos_profiles") != 0;
  const std::set<std::string> messages = columns("messages");
  for (const char* c : {"id", "topic_id", "timestamp", "data"}) {
    if (messages.count(c) == 0) throw BagError(path + ": the messages table has no column " + c);
  }
}

std::vector<DbTopic> ReadTopics(sqlite3* db, const std::string& path, bool has_qos,
                                const ReaderLimits& limits) {
  const std::string what = path + ": cannot read the topics table";
  {
    Statement count(db, "SELECT COUNT(*) FROM topics", what);
    count.Step(what);
    if (static_cast<std::uint64_t>(count.Int(0)) > limits.max_topics) {
      throw BagError(path + ": " + std::to_string(count.Int(0)) + " topics, more than the " +
                     std::to_string(limits.max_topics) + " read here");
    }
  }
  const std::string qos = has_qos ? "offered_qos_profiles" : "''";
  {
    // Types and lengths first: nothing oversized is loaded.
    Statement check(db,
                    "SELECT id, typeof(id), typeof(name), length(name), typeof(type), "
                    "length(type), typeof(serialization_format), length(serialization_format), "
                    "typeof(" +
                        qos + "), length(" + qos + ") FROM topics",
                    what);
    static const char* const kColumns[] = {"name", "type", "serialization_format",
                                           "offered_qos_profiles"};
    while (check.Step(what)) {
      if (check.Type(0) != SQLITE_INTEGER) {
        throw BagError(path + ": a topics row whose id is " + TypeName(check.Type(0)) +
                       ", not an integer");
      }
      const std::string row = path + ": topic id " + std::to_string(check.Int(0));
      for (int c = 0; c < 4; ++c) {
        if (check.Text(2 + 2 * c) != "text") {
          throw BagError(row + ": " + kColumns[c] + " is " + check.Text(2 + 2 * c) + ", not text");
        }
        const auto bytes = static_cast<std::uint64_t>(check.Int(3 + 2 * c));
        const std::size_t limit = c == 3 ? limits.max_qos_bytes : limits.max_name_bytes;
        if (bytes > limit) {
          throw BagError(row + ": " + kColumns[c] + " is " + std::to_string(bytes) +
                         " characters long, more than the " + std::to_string(limit) + " read here");
        }
      }
    }
  }
  std::vector<DbTopic> out;
  Statement s(
      db, "SELECT id, name, type, serialization_format, " + qos + " FROM topics ORDER BY id", what);
  while (s.Step(what)) {
    DbTopic t;
    t.id = s.Int(0);
    t.info = {s.Text(1), s.Text(2), s.Text(3), s.Text(4)};
    if (t.info.name.empty()) {
      throw BagError(path + ": topic id " + std::to_string(t.id) + " has an empty name");
    }
    for (const DbTopic& other : out) {
      if (other.info.name == t.info.name) {
        throw BagError(path + ": topic " + t.info.name + " is in the topics table twice (ids " +
                       std::to_string(other.id) + " and " + std::to_string(t.id) + ")");
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

/// Every message row of the right types and topic; counts and times per topic id.
std::map<std::int64_t, TopicStats> ReadMessageStats(sqlite3* db, const std::string& path) {
  const std::string what = path + ": cannot read the messages table";
  {
    Statement s(db,
                "SELECT id, typeof(topic_id), typeof(timestamp), typeof(data) FROM messages "
                "WHERE typeof(topic_id) != 'integer' OR typeof(timestamp) != 'integer' "
                "OR typeof(data) != 'blob' LIMIT 1",
                what);
    if (s.Step(what)) {
      throw BagError(path + ": message id " + std::to_string(s.Int(0)) + " has topic_id " +
                     s.Text(1) + ", timestamp " + s.Text(2) + " and data " + s.Text(3) +
                     " (a bag has integer, integer and blob)");
    }
  }
  {
    Statement s(db,
                "SELECT COUNT(*), MIN(topic_id), MIN(id) FROM messages "
                "WHERE topic_id NOT IN (SELECT id FROM topics)",
                what);
    s.Step(what);
    if (s.Int(0) > 0) {
      throw BagError(path + ": " + std::to_string(s.Int(0)) + " message" +
                     (s.Int(0) == 1 ? "" : "s") +
                     " of a topic id that the topics table does not have (the first: message id " +
                     std::to_string(s.Int(2)) + ", topic id " + std::to_string(s.Int(1)) + ")");
    }
  }
  std::map<std::int64_t, TopicStats> out;
  Statement s(db,
              "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages "
              "GROUP BY topic_id",
              what);
  while (s.Step(what)) {
    out[s.Int(0)] = {static_cast<std::uint64_t>(s.Int(1)), s.Int(2), s.Int(3)};
    // Times are nanoseconds since the epoch: never negative (then no span
    // of them overflows).
    if (s.Int(2) < 0) {
      throw BagError(path + ": a message of topic id " + std::to_string(s.Int(0)) +
                     " has a negative timestamp (" + std::to_string(s.Int(2)) + " ns)");
    }
  }
  return out;
}

}  // namespace

BagReader::BagReader(const std::string& directory, const ReaderLimits& limits)
    : directory_(directory), limits_(limits) {
  const fs::path dir(directory);
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw BagError(directory + ": no such bag directory");
  if (!fs::is_directory(dir, ec)) {
    throw BagError(directory +
                   ": not a directory (a bag is a directory holding metadata.yaml and .db3 files)");
  }
  const fs::path metadata_path = dir / kMetadataFile;
  const std::string metadata_name = metadata_path.string();
  if (!fs::exists(metadata_path, ec)) {
    throw BagError(metadata_name +
                   ": missing (the recorder did not finish; a bag being recorded has none yet)");
  }
  if (!fs::is_regular_file(metadata_path, ec)) {
    throw BagError(metadata_name + ": not a regular file");
  }
  metadata_ =
      ParseMetadataYaml(ReadSmallFile(metadata_path, limits.max_metadata_bytes), metadata_name);
  const BagMetadata& m = metadata_;
  auto fail = [&](const std::string& what) { throw BagError(metadata_name + ": " + what); };
  if (m.storage_identifier != kStorageIdentifier) {
    fail("storage_identifier is '" + m.storage_identifier + "'; only sqlite3 bags are read");
  }
  if (!m.compression_format.empty() || !m.compression_mode.empty()) {
    fail("compressed (" + m.compression_format + ", " + m.compression_mode +
         "); compressed bags are not read");
  }
  if (m.relative_file_paths.empty()) fail("relative_file_paths names no file");
  if (m.relative_file_paths.size() > limits.max_files) {
    fail(std::to_string(m.relative_file_paths.size()) + " files, more than the " +
         std::to_string(limits.max_files) + " read here");
  }
  if (m.topics.size() > limits.max_topics) {
    fail(std::to_string(m.topics.size()) + " topics, more than the " +
         std::to_string(limits.max_topics) + " read here");
  }
  for (const TopicCount& t : m.topics) {
    if (t.topic.name.size() > limits.max_name_bytes ||
        t.topic.type.size() > limits.max_name_bytes ||
        t.topic.serialization_format.size() > limits.max_name_bytes ||
        t.topic.offered_qos_profiles.size() > limits.max_qos_bytes) {
      fail("topic " + t.topic.name.substr(0, 64) + ": a name, type or QoS text over the limit");
    }
  }
  if (m.version >= 5) {
    if (m.files.size() != m.relative_file_paths.size()) {
      fail("files lists " + std::to_string(m.files.size()) + " files, relative_file_paths " +
           std::to_string(m.relative_file_paths.size()));
    }
    for (std::size_t i = 0; i < m.files.size(); ++i) {
      if (m.files[i].path != m.relative_file_paths[i]) {
        fail("files[" + std::to_string(i) + "] is " + m.files[i].path + ", relative_file_paths[" +
             std::to_string(i) + "] " + m.relative_file_paths[i]);
      }
    }
  }
  std::set<std::string> seen_files;
  for (const std::string& name : m.relative_file_paths) {
    if (!IsPlainFileName(name)) {
      fail("relative_file_paths names '" + name +
           "', not a file name in the bag directory (paths out of it are refused)");
    }
    if (!seen_files.insert(name).second) fail("relative_file_paths names " + name + " twice");
    const fs::path file = dir / name;
    if (!fs::exists(file, ec)) {
      fail("relative_file_paths names " + name + ", which is not in " + directory);
    }
    if (!fs::is_regular_file(file, ec)) fail(name + " is not a regular file");
  }

  // The databases, and what they hold against what metadata.yaml says.
  std::map<std::string, std::size_t> topic_index;  // by name, into metadata_.topics
  for (std::size_t i = 0; i < m.topics.size(); ++i) topic_index[m.topics[i].topic.name] = i;
  std::vector<TopicStats> totals(m.topics.size());
  std::vector<bool> in_db(m.topics.size(), false);
  std::int64_t first = std::numeric_limits<std::int64_t>::max();
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  std::uint64_t count = 0;
  for (std::size_t fi = 0; fi < m.relative_file_paths.size(); ++fi) {
    auto file = std::make_unique<File>();
    file->path = (dir / m.relative_file_paths[fi]).string();
    CheckSqliteHeader(file->path);
    if (sqlite3_open_v2(file->path.c_str(), &file->db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX,
                        nullptr) != SQLITE_OK) {
      throw BagError(file->path + ": cannot open: " +
                     (file->db != nullptr ? sqlite3_errmsg(file->db) : "out of memory"));
    }
    sqlite3_extended_result_codes(file->db, 1);
    sqlite3_busy_timeout(file->db, 2000);
#ifdef SQLITE_DBCONFIG_TRUSTED_SCHEMA
    sqlite3_db_config(file->db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
#endif
    bool has_qos = false;
    CheckTables(file->db, file->path, &has_qos);
    const std::vector<DbTopic> db_topics = ReadTopics(file->db, file->path, has_qos, limits);
    for (const DbTopic& t : db_topics) {
      const auto it = topic_index.find(t.info.name);
      if (it == topic_index.end()) {
        throw BagError(file->path + ": topic " + t.info.name + " (" + t.info.type + ") is not in " +
                       metadata_name);
      }
      const TopicInfo& listed = m.topics[it->second].topic;
      if (listed.type != t.info.type ||
          listed.serialization_format != t.info.serialization_format) {
        throw BagError(file->path + ": topic " + t.info.name + " is " + t.info.type + " (" +
                       t.info.serialization_format + "); " + metadata_name + " says " +
                       listed.type + " (" + listed.serialization_format + ")");
      }
      file->topic_of_id[t.id] = it->second;
      in_db[it->second] = true;
    }
    std::uint64_t file_count = 0;
    std::int64_t file_first = std::numeric_limits<std::int64_t>::max();
    std::int64_t file_last = std::numeric_limits<std::int64_t>::min();
    for (const auto& [id, stats] : ReadMessageStats(file->db, file->path)) {
      TopicStats& total = totals[file->TopicOf(id)];
      total.count += stats.count;
      file_count += stats.count;
      file_first = std::min(file_first, stats.first);
      file_last = std::max(file_last, stats.last);
    }
    if (m.version >= 5) {
      const FileInfo& listed = m.files[fi];
      const std::string which = "files[" + std::to_string(fi) + "] (" + listed.path + ")";
      if (listed.message_count != file_count) {
        fail(which + " has message_count " + std::to_string(listed.message_count) +
             "; the file holds " + std::to_string(file_count));
      }
      if (file_count > 0 &&
          (listed.starting_time_ns != file_first || listed.duration_ns != file_last - file_first)) {
        fail(which + " starts at " + std::to_string(listed.starting_time_ns) + " ns and lasts " +
             std::to_string(listed.duration_ns) + " ns; its messages span " +
             std::to_string(file_first) + " ns + " + std::to_string(file_last - file_first) +
             " ns");
      }
    }
    count += file_count;
    if (file_count > 0) {
      first = std::min(first, file_first);
      last = std::max(last, file_last);
    }
    files_.push_back(std::move(file));
  }
  for (std::size_t i = 0; i < m.topics.size(); ++i) {
    const TopicCount& t = m.topics[i];
    if (!in_db[i]) fail("topic " + t.topic.name + " is in no topics table of the bag's files");
    if (t.message_count != totals[i].count) {
      fail("topic " + t.topic.name + " has message_count " + std::to_string(t.message_count) +
           "; the bag's files hold " + std::to_string(totals[i].count));
    }
  }
  if (m.message_count != count) {
    fail("message_count is " + std::to_string(m.message_count) + "; the bag's files hold " +
         std::to_string(count));
  }
  if (count > 0 && (m.starting_time_ns != first || m.duration_ns != last - first)) {
    fail("starting_time " + std::to_string(m.starting_time_ns) + " ns and duration " +
         std::to_string(m.duration_ns) + " ns; the messages span " + std::to_string(first) +
         " ns + " + std::to_string(last - first) + " ns");
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::error_code size_ec;
    if (entry.is_regular_file(size_ec)) {
      const auto size = entry.file_size(size_ec);
      if (!size_ec) bag_size_ += size;
    }
  }
  selected_.assign(m.topics.size(), true);
}

BagReader::~BagReader() = default;

int BagReader::FindTopic(const std::string& name) const {
  for (std::size_t i = 0; i < metadata_.topics.size(); ++i) {
    if (metadata_.topics[i].topic.name == name) return static_cast<int>(i);
  }
  return -1;
}

void BagReader::SetTopicFilter(const std::vector<std::string>& names) {
  if (started_) throw BagError(directory_ + ": the topic filter is set before reading");
  std::vector<bool> selected(metadata_.topics.size(), false);
  for (const std::string& name : names) {
    const int index = FindTopic(name);
    if (index < 0) {
      std::string known;
      for (const TopicCount& t : metadata_.topics)
        known += (known.empty() ? "" : ", ") + t.topic.name;
      throw BagError(directory_ + ": no topic " + name +
                     " in the bag (it has: " + (known.empty() ? "none" : known) + ")");
    }
    selected[static_cast<std::size_t>(index)] = true;
  }
  selected_ = selected;
}

void BagReader::Start() {
  started_ = true;
  for (auto& file : files_) {
    std::string ids;
    for (const auto& [id, topic] : file->topic_of_id) {
      if (selected_[topic]) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    }
    if (ids.empty()) continue;
    // length(data) reads the record header only: an oversized message is
    // refused before its bytes are loaded.
    file->rows = std::make_unique<Statement>(
        file->db,
        "SELECT id, topic_id, timestamp, length(data), CASE WHEN length(data) <= " +
            std::to_string(limits_.max_message_bytes) +
            " THEN data END FROM messages WHERE topic_id IN (" + ids + ") ORDER BY timestamp, id",
        file->path + ": cannot read the messages");
  }
}

bool BagReader::Next(BagMessage* message) {
  if (!started_) {
    Start();
    for (auto& file : files_) {
      if (!file->rows) continue;
      file->has_row = file->rows->Step(file->path + ": cannot read the messages");
      if (file->has_row) {
        file->id = file->rows->Int(0);
        file->time_ns = file->rows->Int(2);
        file->topic = file->TopicOf(file->rows->Int(1));
      }
    }
  }
  std::size_t best = files_.size();
  for (std::size_t i = 0; i < files_.size(); ++i) {
    if (!files_[i]->has_row) continue;
    if (best == files_.size() || files_[i]->time_ns < files_[best]->time_ns) best = i;
  }
  if (best == files_.size()) return false;
  File& file = *files_[best];
  Statement& rows = *file.rows;
  const auto bytes = static_cast<std::uint64_t>(rows.Int(3));
  const TopicInfo& topic = metadata_.topics[file.topic].topic;
  if (bytes > limits_.max_message_bytes) {
    throw BagError(file.path + ": message id " + std::to_string(file.id) + " on " + topic.name +
                   " is " + std::to_string(bytes) + " bytes, more than the " +
                   std::to_string(limits_.max_message_bytes) + " read here");
  }
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(rows.get(), 4));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(rows.get(), 4));
  if (size != bytes) {
    throw BagError(file.path + ": message id " + std::to_string(file.id) + " on " + topic.name +
                   ": cannot read its data (" + sqlite3_errmsg(file.db) + ")");
  }
  message->time_ns = file.time_ns;
  message->topic = file.topic;
  message->file = best;
  message->row_id = file.id;
  message->data.assign(data, data + size);
  file.has_row = rows.Step(file.path + ": cannot read the messages");
  if (file.has_row) {
    file.id = rows.Int(0);
    file.time_ns = rows.Int(2);
    file.topic = file.TopicOf(rows.Int(1));
  }
  return true;
}

}  // namespace sigmaplan::bag
