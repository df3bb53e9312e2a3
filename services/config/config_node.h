// The parsed text-format config files' messages with their file positions,
// for errors that name file:line:column and the field path; shared by the
// scenario loader and the scenario family's drawing. Internal to
// services/config.
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "services/config/scenario_config.h"
#include "services/config/text_format_errors.h"

namespace sigmaplan::config_detail {

/// [m] Positions in a scenario (goal, starts, routes, walls, obstacles,
/// family regions) must lie within this of the origin, as the services'
/// positions on the wire: a goal at 1e200 m made every sampled cost infinite.
inline constexpr double kMaxPosition = 1e6;

namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;
using ParseLocation = pb::TextFormat::ParseLocation;

template <typename T>
inline std::string Show(T value) {
  std::ostringstream os;
  os << std::setprecision(12) << value;
  return os.str();
}

/// One message of the parsed file: where it is, its field path and the parse
/// info of its fields (null when the parser recorded none).
class Node {
 public:
  Node(const std::string* source, const pb::Message* message, const ParseInfoTree* tree,
       std::string path, ParseLocation location)
      : source_(source),
        message_(message),
        tree_(tree),
        path_(std::move(path)),
        location_(location) {}

  /// Child message `name` (index >= 0 for an element of a repeated field).
  Node Child(const pb::Message& child, const char* name, int index = -1) const {
    const pb::FieldDescriptor* field = Field(name);
    const ParseInfoTree* tree = tree_ ? tree_->GetTreeForNested(field, index) : nullptr;
    return {source_, &child, tree, FieldPath(name, index), Location(name, index)};
  }

  /// Error at field `name` of this message.
  [[noreturn]] void Fail(const char* name, const std::string& what, int index = -1) const {
    const ParseLocation loc = Location(name, index);
    throw ConfigError(Position(*source_, loc.line, loc.column) + ": " + FieldPath(name, index) +
                      ": " + what);
  }

  /// Error about this message as a whole.
  [[noreturn]] void FailHere(const std::string& what) const {
    throw ConfigError(Position(*source_, location_.line, location_.column) + ": " +
                      (path_.empty() ? std::string("<top level>") : path_) + ": " + what);
  }

  const std::string& path() const { return path_; }

 private:
  const pb::FieldDescriptor* Field(const char* name) const {
    const pb::FieldDescriptor* field = message_->GetDescriptor()->FindFieldByName(name);
    if (field == nullptr) {
      throw std::logic_error("config: no field " + std::string(name) + " in " +
                             message_->GetDescriptor()->full_name());
    }
    return field;
  }

  ParseLocation Location(const char* name, int index) const {
    const pb::FieldDescriptor* field = Field(name);
    if (field->is_repeated() && index < 0) {
      // The repeated field as a whole: where its first value is.
      if (message_->GetReflection()->FieldSize(*message_, field) == 0) return location_;
      index = 0;
    }
    if (tree_ != nullptr) {
      const ParseLocation loc = tree_->GetLocation(field, index);
      if (loc.line >= 0) {
        return loc;
      }
    }
    return location_;
  }

  std::string FieldPath(const char* name, int index) const {
    std::string p = path_.empty() ? std::string(name) : path_ + "." + name;
    if (index >= 0) {
      p += "[" + std::to_string(index) + "]";
    }
    return p;
  }

  const std::string* source_;
  const pb::Message* message_;
  const ParseInfoTree* tree_;
  std::string path_;
  ParseLocation location_;
};

}  // namespace sigmaplan::config_detail
