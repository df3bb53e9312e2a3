#include "services/nodes/tf_buffer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace sigmaplan::nodes {

Transform2 Compose(const Transform2& a, const Transform2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y,
          std::remainder(a.yaw + b.yaw, 2.0 * M_PI)};
}

Transform2 Inverse(const Transform2& t) {
  const double c = std::cos(t.yaw), s = std::sin(t.yaw);
  return {-(c * t.x + s * t.y), s * t.x - c * t.y, -t.yaw};
}

bool TfBuffer::Set(const msgs::TransformStamped& t, bool is_static, double max_coordinate,
                   std::string* why) {
  const std::string& child = t.child_frame_id;
  const std::string& parent = t.header.frame_id;
  if (child.empty() || parent.empty()) {
    *why = "a transform with an empty frame id";
    return false;
  }
  if (child.size() > kMaxFrameIdLength || parent.size() > kMaxFrameIdLength) {
    *why = "a transform with a frame id of " +
           std::to_string(std::max(child.size(), parent.size())) + " bytes (at most " +
           std::to_string(kMaxFrameIdLength) + ")";
    return false;
  }
  if (child == parent) {
    *why = "a transform of frame '" + child + "' to itself";
    return false;
  }
  if (!std::isfinite(t.transform.x) || !std::isfinite(t.transform.y) ||
      !std::isfinite(t.transform.yaw)) {
    *why = "the transform " + parent + " -> " + child + " is not finite";
    return false;
  }
  if (std::max(std::abs(t.transform.x), std::abs(t.transform.y)) > max_coordinate) {
    *why = "the transform " + parent + " -> " + child + " moves beyond " +
           std::to_string(max_coordinate) + " m";
    return false;
  }
  auto it = frames_.find(child);
  if (it == frames_.end() && frames_.size() >= kMaxFrames) {
    *why = "more than " + std::to_string(kMaxFrames) + " frames";
    return false;
  }
  // The new parent must not be the child or below it.
  std::string up = parent;
  for (int depth = 0; depth < kMaxDepth; ++depth) {
    auto p = frames_.find(up);
    if (p == frames_.end()) break;
    if (p->second.parent == child) {
      *why = "the transform " + parent + " -> " + child + " would close a loop of frames";
      return false;
    }
    up = p->second.parent;
  }
  if (it != frames_.end() && !is_static && !it->second.is_static &&
      t.header.stamp_ns < it->second.stamp_ns) {
    return true;  // an older transform than the one kept: late, not wrong
  }
  frames_[child] = {parent, t.transform, t.header.stamp_ns, is_static};
  return true;
}

bool TfBuffer::ToRoot(const std::string& frame, std::int64_t at_ns, std::int64_t tolerance_ns,
                      Transform2* out, std::string* root, std::string* why) const {
  Transform2 acc;  // root ← frame, built from the frame upwards
  std::string current = frame;
  for (int depth = 0; depth < kMaxDepth; ++depth) {
    auto it = frames_.find(current);
    if (it == frames_.end()) {
      *out = acc;
      *root = current;
      return true;
    }
    const Entry& e = it->second;
    if (!e.is_static && std::llabs(e.stamp_ns - at_ns) > tolerance_ns) {
      const std::int64_t early_ms = (at_ns - e.stamp_ns) / 1'000'000;
      *why = "the transform " + e.parent + " -> " + current + " is stamped " +
             std::to_string(std::llabs(early_ms)) + (early_ms > 0 ? " ms before" : " ms after") +
             " the time it is used at (tolerance " + std::to_string(tolerance_ns / 1'000'000) +
             " ms)";
      return false;
    }
    acc = Compose(e.transform, acc);
    current = e.parent;
  }
  *why = "frame '" + frame + "' has more than " + std::to_string(kMaxDepth) + " parents";
  return false;
}

bool TfBuffer::Lookup(const std::string& target, const std::string& source, std::int64_t at_ns,
                      std::int64_t tolerance_ns, Transform2* out, std::string* why) const {
  Transform2 root_source, root_target;
  std::string root_of_source, root_of_target;
  if (!ToRoot(source, at_ns, tolerance_ns, &root_source, &root_of_source, why) ||
      !ToRoot(target, at_ns, tolerance_ns, &root_target, &root_of_target, why)) {
    return false;
  }
  if (root_of_source != root_of_target) {
    *why = "no transform from '" + source + "' to '" + target +
           "' (on /tf and /tf_static: " + std::to_string(frames_.size()) + " frames)";
    return false;
  }
  *out = Compose(Inverse(root_target), root_source);
  return true;
}

}  // namespace sigmaplan::nodes
