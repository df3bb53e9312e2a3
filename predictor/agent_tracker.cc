#include "predictor/agent_tracker.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "predictor/param_check.h"

namespace sigmaplan {
namespace {

// The same acceptance test as ConstantVelocityKalmanFilter applies to R, so
// that a detection the tracker accepts is one the filter accepts:
// |C(0,1) - C(1,0)| within kSymmetryTolerance of the largest |C(i,j)|, and
// every squared Cholesky pivot of the symmetric part at least
// kMinRelativePivot of its largest diagonal entry.
constexpr double kSymmetryTolerance = 1e-9;
constexpr double kMinRelativePivot = 1e-12;

// Division (not multiplication by 1e-9) is correctly rounded, so a stamp
// difference of 50'000'000 ns gives exactly the double 0.05.
constexpr double kNanosecondsPerSecond = 1e9;

bool PositiveDefinite(const Eigen::Matrix2d& c) {
  const double scale = c.cwiseAbs().maxCoeff();
  if (std::abs(c(0, 1) - c(1, 0)) > kSymmetryTolerance * scale) return false;
  const Eigen::Matrix2d symmetric = 0.5 * (c + c.transpose());
  const Eigen::LLT<Eigen::Matrix2d> llt(symmetric);
  if (llt.info() != Eigen::Success) return false;
  const double min_pivot_sq = llt.matrixLLT().diagonal().array().square().minCoeff();
  return min_pivot_sq > kMinRelativePivot * symmetric.diagonal().maxCoeff();
}

// b - a for b >= a, exact even where the signed difference would overflow.
std::uint64_t Elapsed(std::int64_t a, std::int64_t b) {
  return static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a);
}

std::string Vec(const Eigen::Vector2d& v) {
  std::ostringstream os;
  os << '(' << v.x() << ", " << v.y() << ')';
  return os.str();
}

std::string Mat(const Eigen::Matrix2d& m) {
  std::ostringstream os;
  os << "[[" << m(0, 0) << ", " << m(0, 1) << "], [" << m(1, 0) << ", " << m(1, 1) << "]]";
  return os.str();
}

}  // namespace

const char* TrackerKindName(TrackerKind kind) {
  switch (kind) {
    case TrackerKind::kDirect:
      return "direct";
    case TrackerKind::kKalman:
      return "kalman";
  }
  return "unknown";
}

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNonFinitePosition:
      return "non_finite_position";
    case RejectReason::kNonFiniteCovariance:
      return "non_finite_covariance";
    case RejectReason::kCovarianceNotPositiveDefinite:
      return "covariance_not_positive_definite";
    case RejectReason::kStampNotIncreasing:
      return "stamp_not_increasing";
    case RejectReason::kTooManyAgents:
      return "too_many_agents";
    case RejectReason::kDuplicateId:
      return "duplicate_id";
    case RejectReason::kPositionOutOfRange:
      return "position_out_of_range";
    case RejectReason::kFilterRejected:
      return "filter_rejected";
  }
  return "unknown";
}

void ValidateTrackerParams(const TrackerParams& p) {
  RequireParam(p.kind == TrackerKind::kDirect || p.kind == TrackerKind::kKalman, "tracker.kind",
               "kDirect or kKalman", static_cast<int>(p.kind));
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"tracker.belief_variance", p.belief_variance},
        {"tracker.measurement_std", p.measurement_std},
        {"tracker.accel_noise_psd", p.accel_noise_psd},
        {"tracker.initial_velocity_variance", p.initial_velocity_variance},
        {"tracker.max_position", p.max_position}}) {
    RequireParam(std::isfinite(value) && value > 0, name, "> 0", value);
  }
  RequireParam(p.track_timeout_ns > 0, "tracker.track_timeout_ns", "> 0", p.track_timeout_ns);
  RequireParam(p.max_agents > 0 && p.max_agents <= kMaxTrackedAgents, "tracker.max_agents",
               "in [1, 10000]", p.max_agents);
  // The filter's own parameters, once squared / converted (cannot fail for
  // finite positive inputs unless measurement_std² underflows).
  RequireParam(p.measurement_std * p.measurement_std > 0, "tracker.measurement_std",
               "> 0 when squared", p.measurement_std);
}

AgentTracker::AgentTracker(const TrackerParams& params) : params_(params) {
  ValidateTrackerParams(params_);
  kalman_.accel_noise_psd = params_.accel_noise_psd;
  kalman_.measurement_variance = params_.measurement_std * params_.measurement_std;
  kalman_.initial_velocity_variance = params_.initial_velocity_variance;
  // A live track is at most track_timeout_ns old, so the filter never has to
  // bridge a longer gap (same conversion as the filter's, so it is monotone).
  kalman_.max_dt = static_cast<double>(params_.track_timeout_ns) * 1e-9;
  ValidateKalmanParams(kalman_);
}

TrackerUpdate AgentTracker::Update(std::int64_t stamp_ns,
                                   const std::vector<Detection>& detections) {
  TrackerUpdate out;
  auto reject_batch = [&](RejectReason reason, std::string message) {
    out.batch_rejected = true;
    out.batch_reason = reason;
    out.batch_message = std::move(message);
    for (std::size_t i = 0; i < detections.size(); ++i) {
      out.rejected.push_back(
          Rejection{static_cast<int>(i), detections[i].id, reason, out.batch_message});
    }
    return out;
  };
  if (has_stamp_ && stamp_ns <= last_stamp_ns_) {
    std::ostringstream os;
    os << "batch stamp " << stamp_ns << " ns is not after the last batch stamp " << last_stamp_ns_
       << " ns";
    return reject_batch(RejectReason::kStampNotIncreasing, os.str());
  }
  if (detections.size() > static_cast<std::size_t>(params_.max_agents)) {
    std::ostringstream os;
    os << "batch has " << detections.size() << " detections, more than max_agents "
       << params_.max_agents;
    return reject_batch(RejectReason::kTooManyAgents, os.str());
  }
  has_stamp_ = true;
  last_stamp_ns_ = stamp_ns;

  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (Elapsed(it->second.last_seen_ns, stamp_ns) >
        static_cast<std::uint64_t>(params_.track_timeout_ns)) {
      out.lost.push_back(it->first);
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }

  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    auto reject = [&](RejectReason reason, const std::string& what) {
      out.rejected.push_back(
          Rejection{static_cast<int>(i), d.id, reason, "id " + std::to_string(d.id) + ": " + what});
    };
    if (!seen.insert(d.id).second) {
      reject(RejectReason::kDuplicateId, "detected more than once in the batch");
      continue;
    }
    if (!d.position.allFinite()) {
      reject(RejectReason::kNonFinitePosition, "position " + Vec(d.position) + " not finite");
      continue;
    }
    if (d.position.cwiseAbs().maxCoeff() > params_.max_position) {
      std::ostringstream os;
      os << "position " << Vec(d.position) << " outside |x|, |y| <= " << params_.max_position
         << " m";
      reject(RejectReason::kPositionOutOfRange, os.str());
      continue;
    }
    if (d.has_covariance && !d.covariance.allFinite()) {
      reject(RejectReason::kNonFiniteCovariance, "covariance " + Mat(d.covariance) + " not finite");
      continue;
    }
    if (d.has_covariance && !PositiveDefinite(d.covariance)) {
      reject(RejectReason::kCovarianceNotPositiveDefinite,
             "covariance " + Mat(d.covariance) + " not symmetric positive definite");
      continue;
    }

    auto found = tracks_.find(d.id);
    const bool birth = found == tracks_.end();
    if (params_.kind == TrackerKind::kKalman) {
      const Eigen::Matrix2d R =
          d.has_covariance
              ? d.covariance
              : Eigen::Matrix2d(kalman_.measurement_variance * Eigen::Matrix2d::Identity());
      KalmanStatus status;
      if (birth) {
        ConstantVelocityKalmanFilter filter(kalman_);
        status = filter.Initialize(d.position, R, stamp_ns);
        if (status == KalmanStatus::kOk) {
          tracks_.emplace(d.id, Track{d.position, Eigen::Vector2d::Zero(), stamp_ns, filter});
        }
      } else {
        status = found->second.filter.Update(d.position, R, stamp_ns);
        if (status == KalmanStatus::kOk) found->second.last_seen_ns = stamp_ns;
      }
      if (status != KalmanStatus::kOk) {
        reject(RejectReason::kFilterRejected,
               std::string("Kalman filter refused the detection: ") + StatusName(status));
        continue;
      }
    } else if (birth) {
      tracks_.emplace(d.id, Track{d.position, Eigen::Vector2d::Zero(), stamp_ns,
                                  ConstantVelocityKalmanFilter(kalman_)});
    } else {
      Track& t = found->second;
      const double dt_s =
          static_cast<double>(Elapsed(t.last_seen_ns, stamp_ns)) / kNanosecondsPerSecond;
      t.velocity = (d.position - t.position) / dt_s;
      t.position = d.position;
      t.last_seen_ns = stamp_ns;
    }
    if (birth) out.born.push_back(d.id);
    ++out.accepted;
  }
  std::sort(out.born.begin(), out.born.end());
  return out;
}

std::vector<TrackedBelief> AgentTracker::Beliefs(std::int64_t stamp_ns) const {
  std::vector<TrackedBelief> out;
  out.reserve(tracks_.size());
  for (const auto& [id, t] : tracks_) {
    if (stamp_ns > t.last_seen_ns &&
        Elapsed(t.last_seen_ns, stamp_ns) > static_cast<std::uint64_t>(params_.track_timeout_ns)) {
      continue;  // would be lost by an Update at stamp_ns
    }
    TrackedBelief b;
    b.id = id;
    b.last_seen_ns = t.last_seen_ns;
    if (params_.kind == TrackerKind::kKalman) {
      Eigen::Vector4d mean = t.filter.mean();
      Eigen::Matrix4d cov = t.filter.covariance();
      if (stamp_ns > t.filter.time_ns()) {
        // Cannot fail: initialised, not backwards, gap <= timeout = max_dt.
        if (t.filter.PredictAt(stamp_ns, &mean, &cov) != KalmanStatus::kOk) continue;
      }
      b.mean = mean.head<2>();
      b.cov = cov.topLeftCorner<2, 2>();
      b.velocity = mean.tail<2>();
    } else {
      b.mean = t.position;
      b.cov = params_.belief_variance * Eigen::Matrix2d::Identity();
      b.velocity = t.velocity;
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace sigmaplan
