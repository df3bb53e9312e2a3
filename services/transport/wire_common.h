// Conversions every backend's wire converter shares: the ROS 2 time split,
// planar poses as quaternions, and the shape check of matrices sent as flat
// sequences. Vendor-neutral; the converters only move fields.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace sigmaplan::transport::wire {

/// builtin_interfaces/Time and Duration: sec plus nanosec in [0, 1e9).
struct SecNanosec {
  std::int32_t sec{0};
  std::uint32_t nanosec{0};
};

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

inline SecNanosec SplitNs(std::int64_t ns) {
  std::int64_t sec = ns / kNanosPerSecond;
  std::int64_t rem = ns % kNanosPerSecond;
  if (rem < 0) {
    rem += kNanosPerSecond;
    --sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

inline std::int64_t JoinNs(std::int32_t sec, std::uint32_t nanosec) {
  return static_cast<std::int64_t>(sec) * kNanosPerSecond + nanosec;
}

/// Yaw of any unit quaternion (roll and pitch are dropped: planar robot).
inline double YawOf(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

/// The quaternion of a rotation by `yaw` about z: (0, 0, sin(yaw/2), cos(yaw/2)).
inline double QuaternionZ(double yaw) { return std::sin(0.5 * yaw); }
inline double QuaternionW(double yaw) { return std::cos(0.5 * yaw); }

/// False with *error set unless a flat sequence of `size` values can be a
/// matrix with `rows` rows.
inline bool CheckRows(std::size_t size, int rows, const char* field, std::string* error) {
  if (size % static_cast<std::size_t>(rows) == 0) return true;
  *error = std::string(field) + " has " + std::to_string(size) + " values, not a multiple of " +
           std::to_string(rows);
  return false;
}

/// False with *error set if a worker id is longer than `max_length` bytes
/// (msgs::kMaxWorkerIdLength).
inline bool CheckWorkerId(const std::string& id, std::size_t max_length, const char* field,
                          std::string* error) {
  if (id.size() <= max_length) return true;
  *error = std::string(field) + " is a worker id of " + std::to_string(id.size()) +
           " bytes, at most " + std::to_string(max_length);
  return false;
}

/// False with *error set if a path has more than `max_poses` poses
/// (msgs::kMaxPathPoses).
inline bool CheckPathPoses(std::size_t poses, std::size_t max_poses, std::string* error) {
  if (poses <= max_poses) return true;
  *error = "path of " + std::to_string(poses) + " poses, at most " + std::to_string(max_poses);
  return false;
}

/// False with *error set unless an occupancy grid's data holds its width x
/// height cells.
inline bool CheckGridShape(std::uint32_t width, std::uint32_t height, std::size_t cells,
                           std::string* error) {
  if (static_cast<std::uint64_t>(width) * height == cells) return true;
  *error = "occupancy grid of " + std::to_string(width) + " x " + std::to_string(height) +
           " cells has " + std::to_string(cells) + " values";
  return false;
}

/// False with *error set unless a plan's matrices have the shape every
/// reader relies on: at least one control (2 x H, H >= 1) and one state more
/// than controls (3 x (H + 1)).
inline bool CheckPlanShape(std::ptrdiff_t controls, std::ptrdiff_t states, std::string* error) {
  if (controls >= 1 && states == controls + 1) return true;
  *error = "plan has " + std::to_string(controls) + " controls and " + std::to_string(states) +
           " states; expected H >= 1 controls and H + 1 states";
  return false;
}

}  // namespace sigmaplan::transport::wire
