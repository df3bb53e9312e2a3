// The transforms of /tf and /tf_static (tf2_msgs/TFMessage), kept as a tree
// of frames so that a pose in one frame can be had in another, as tf2's
// buffer does for a planar robot: the latest transform of each child frame
// (no interpolation in time), static ones valid forever, dynamic ones
// checked against the time they are used at. DDS-free: the nodes feed it.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "services/transport/messages.h"

namespace sigmaplan::nodes {

/// A planar rigid transform is a msgs::Pose2, the pose of the child frame
/// in the parent: a point p of the child is R(yaw) p + (x, y) in the parent.
using Transform2 = msgs::Pose2;

/// a ∘ b: b's child frame in a's parent frame (b's parent = a's child).
Transform2 Compose(const Transform2& a, const Transform2& b);
Transform2 Inverse(const Transform2& t);

class TfBuffer {
 public:
  /// Most frames kept; transforms of further new frames are refused.
  static constexpr std::size_t kMaxFrames = 1000;
  /// Longest chain of parents followed (a loop in the tree stops there).
  static constexpr int kMaxDepth = 64;
  /// Longest frame id [bytes] kept: a peer's 1000 frames of a megabyte each
  /// would otherwise hold a gigabyte.
  static constexpr std::size_t kMaxFrameIdLength = 256;

  /// Stores `t` as its child frame's transform unless it is bad (returns
  /// false with *why set: an empty, over-long or self-parented frame, a value that is
  /// not finite or beyond max_coordinate, a new frame past kMaxFrames, or a
  /// child frame whose parent would become its own descendant). A dynamic
  /// transform stamped before the one kept is ignored (true: not an error).
  bool Set(const msgs::TransformStamped& t, bool is_static, double max_coordinate,
           std::string* why);

  /// The pose of `source`'s origin in `target` (the transform target ←
  /// source), from the transforms kept, every dynamic one on the way stamped
  /// within tolerance_ns of at_ns. False with *why set when there is no such
  /// chain of frames or a transform on it is too old or too new.
  bool Lookup(const std::string& target, const std::string& source, std::int64_t at_ns,
              std::int64_t tolerance_ns, Transform2* out, std::string* why) const;

  std::size_t frames() const { return frames_.size(); }

 private:
  struct Entry {
    std::string parent;
    Transform2 transform;  ///< the child in the parent
    std::int64_t stamp_ns{0};
    bool is_static{false};
  };
  /// The transform root ← frame and the root's name, each dynamic step
  /// within tolerance; false with *why set.
  bool ToRoot(const std::string& frame, std::int64_t at_ns, std::int64_t tolerance_ns,
              Transform2* out, std::string* root, std::string* why) const;

  std::map<std::string, Entry> frames_;  ///< by child frame
};

}  // namespace sigmaplan::nodes
