// Multi-agent tracker: batches of position detections, keyed by detection id,
// to one belief per person (mean, covariance, velocity).
//
// Two observation models (TrackerKind):
//   * kDirect, the paper's (docs/ALGORITHM.md §5): mean = the last detected position,
//     covariance = belief_variance * I, velocity = the finite difference of
//     the last two detections of that id over their stamp difference (zero
//     for a track's first detection). A detection's covariance is checked
//     but not used.
//   * kKalman: one ConstantVelocityKalmanFilter (predictor/kalman_filter.h)
//     per track; beliefs are predicted to the requested stamp.
//
// Bad input is rejected with a named RejectReason and never changes the
// state it was rejected from; one bad detection never drops the good ones of
// its batch. Times are int64 nanoseconds on any monotonic clock. The tracker
// has no global state and no randomness.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "predictor/kalman_filter.h"

namespace sigmaplan {

enum class TrackerKind {
  kDirect,  ///< paper: mean = detection, covariance = belief_variance * I
  kKalman,  ///< constant-velocity Kalman filter per track
};

/// Lower-case name: "direct", "kalman"; "unknown" otherwise.
const char* TrackerKindName(TrackerKind kind);

/// The most people a tracker (and so a planner) may be configured for.
inline constexpr int kMaxTrackedAgents = 10000;

/// Parameters of AgentTracker. ValidateTrackerParams says which must hold.
struct TrackerParams {
  TrackerKind kind{TrackerKind::kDirect};
  double belief_variance{0.05};                ///< [m²] per axis, kDirect covariance; > 0
  double measurement_std{0.1};                 ///< [m] kKalman R = std² I without covariance; > 0
  double accel_noise_psd{1.0};                 ///< [m²/s³] kKalman process noise q; > 0
  double initial_velocity_variance{4.0};       ///< [m²/s²] kKalman velocity prior per axis; > 0
  std::int64_t track_timeout_ns{500'000'000};  ///< [ns] undetected this long: lost; > 0
  int max_agents{256};                         ///< larger batches are rejected whole; > 0
  double max_position{1.0e4};                  ///< [m] |x|, |y| above it rejected; > 0
};

/// Throws std::invalid_argument naming the field, e.g.
/// "tracker.belief_variance must be > 0, got -1".
void ValidateTrackerParams(const TrackerParams& params);

/// One detected person at a batch's stamp.
struct Detection {
  std::uint32_t id{0};                                  ///< track key
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};    ///< [m] world frame
  bool has_covariance{false};                           ///< covariance is meaningful
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Zero()};  ///< [m²] of position
};

/// Why a detection (or a whole batch) was not used. Values are stable.
enum class RejectReason {
  kNonFinitePosition = 0,              ///< NaN or inf in position
  kNonFiniteCovariance = 1,            ///< NaN or inf in covariance (has_covariance)
  kCovarianceNotPositiveDefinite = 2,  ///< not symmetric within a tolerance, or not PD
  kStampNotIncreasing = 3,             ///< batch stamp <= the last accepted one (whole batch)
  kTooManyAgents = 4,                  ///< batch larger than max_agents (whole batch)
  kDuplicateId = 5,                    ///< id already detected earlier in the batch
  kPositionOutOfRange = 6,             ///< |x| or |y| > max_position
  kFilterRejected = 7,                 ///< the Kalman filter refused it (defensive)
};

/// Number of RejectReason values (for per-reason counters).
inline constexpr int kRejectReasonCount = 8;

/// Stable snake_case name, e.g. "non_finite_position"; "unknown" otherwise.
const char* RejectReasonName(RejectReason reason);

struct Rejection {
  int index{0};         ///< position of the detection in its batch
  std::uint32_t id{0};  ///< its id
  RejectReason reason{RejectReason::kNonFinitePosition};
  std::string message;  ///< for logs, e.g. "id 3: position (nan, 1) not finite"
};

/// What one Update did.
struct TrackerUpdate {
  int accepted{0};                  ///< detections fused into tracks
  std::vector<Rejection> rejected;  ///< one per rejected detection, in batch order
  bool batch_rejected{false};       ///< the whole batch was refused; state untouched
  RejectReason batch_reason{RejectReason::kStampNotIncreasing};  ///< valid if batch_rejected
  std::string batch_message;                                     ///< valid if batch_rejected
  std::vector<std::uint32_t> born;  ///< ids whose track started in this batch, ascending
  std::vector<std::uint32_t> lost;  ///< ids lost (timed out) at this stamp, ascending
};

/// A live track's belief, in predictor terms (the planner's AgentBelief
/// carries the same three fields).
struct TrackedBelief {
  std::uint32_t id{0};
  Eigen::Vector2d mean{Eigen::Vector2d::Zero()};      ///< [m]
  Eigen::Matrix2d cov{Eigen::Matrix2d::Identity()};   ///< [m²]
  Eigen::Vector2d velocity{Eigen::Vector2d::Zero()};  ///< [m/s]
  std::int64_t last_seen_ns{0};                       ///< stamp of its last detection
};

class AgentTracker {
 public:
  /// Throws std::invalid_argument naming the field on bad params.
  explicit AgentTracker(const TrackerParams& params);

  /// Fuses one batch of detections taken at stamp_ns. In order:
  ///  1. stamp_ns <= the last accepted batch stamp: kStampNotIncreasing, and
  ///     more detections than max_agents: kTooManyAgents; either rejects the
  ///     whole batch and leaves every track untouched;
  ///  2. tracks undetected for more than track_timeout_ns at stamp_ns are
  ///     lost (reported in `lost`);
  ///  3. each detection is checked (duplicate id, position, covariance) and,
  ///     if good, starts a track (reported in `born`) or updates its track.
  /// An empty batch is valid: it advances the stamp and expires tracks.
  TrackerUpdate Update(std::int64_t stamp_ns, const std::vector<Detection>& detections);

  /// Beliefs of the tracks live at stamp_ns (detected within
  /// track_timeout_ns of it), sorted by id. kKalman: predicted to stamp_ns
  /// (to the track's own time if stamp_ns is earlier); kDirect: as last
  /// updated.
  std::vector<TrackedBelief> Beliefs(std::int64_t stamp_ns) const;

  const TrackerParams& params() const { return params_; }
  /// Number of tracks not yet lost (as of the last Update).
  int track_count() const { return static_cast<int>(tracks_.size()); }
  /// Stamp of the last accepted batch; meaningless before the first.
  std::int64_t last_stamp_ns() const { return last_stamp_ns_; }
  bool has_stamp() const { return has_stamp_; }

 private:
  struct Track {
    Eigen::Vector2d position{Eigen::Vector2d::Zero()};  // kDirect: last detection [m]
    Eigen::Vector2d velocity{Eigen::Vector2d::Zero()};  // kDirect [m/s]
    std::int64_t last_seen_ns{0};
    ConstantVelocityKalmanFilter filter;  // kKalman
  };

  TrackerParams params_;
  KalmanParams kalman_;
  std::map<std::uint32_t, Track> tracks_;  // ordered by id
  std::int64_t last_stamp_ns_{0};
  bool has_stamp_{false};
};

}  // namespace sigmaplan
