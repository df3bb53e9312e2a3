// The YAML that rosbag2 writes, and no more: block mappings and sequences
// indented by spaces, plain, single- and double-quoted scalars on one line,
// the empty flow collections "[]" and "{}", comments. Enough to read any
// metadata.yaml (and offered_qos_profiles string) that rosbag2's yaml-cpp
// emitter produces, with every limit explicit so that a hostile file gives
// an error, not a crash or an unbounded allocation. Anchors, aliases, tags,
// block scalars, multi-line scalars and non-empty flow collections are
// refused by name.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sigmaplan::bag::yaml {

/// What Parse refuses; what() is "line N: what".
class YamlError : public std::runtime_error {
 public:
  YamlError(int line, const std::string& what)
      : std::runtime_error("line " + std::to_string(line) + ": " + what), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

struct Node {
  enum class Kind { kNull, kScalar, kMap, kSeq };
  Kind kind{Kind::kNull};
  std::string scalar;  ///< kScalar: the value, quotes and escapes resolved
  bool quoted{false};  ///< kScalar: it was written in quotes (so never null)
  std::vector<std::pair<std::string, Node>> map;  ///< kMap, in file order; keys unique
  std::vector<Node> seq;                          ///< kSeq
  int line{0};                                    ///< where it starts (1-based)

  /// The value of `key` in a mapping; null if absent or not a mapping.
  const Node* Find(const std::string& key) const;
};

struct Limits {
  std::size_t max_bytes{16u << 20};  ///< the whole text
  int max_depth{64};                 ///< nested collections
  std::size_t max_nodes{1u << 20};   ///< scalars and collections together
};

/// The single document of `text`; an empty document is a null node.
/// Throws YamlError.
Node Parse(const std::string& text, const Limits& limits = {});

/// `value` as a YAML scalar: plain where YAML reads it back as this same
/// string, else double-quoted with escapes (as yaml-cpp's emitter does, e.g.
/// "" for the empty string and "a\nb" for a string with a newline).
std::string Scalar(const std::string& value);

}  // namespace sigmaplan::bag::yaml
