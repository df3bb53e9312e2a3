#include "predictor/agent_tracker.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sigmaplan {
namespace {

constexpr std::int64_t kStepNs = 50'000'000;  // 50 ms, the case-1 step
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Detection At(std::uint32_t id, double x, double y) {
  Detection d;
  d.id = id;
  d.position = {x, y};
  return d;
}

Detection WithCovariance(Detection d, const Eigen::Matrix2d& c) {
  d.has_covariance = true;
  d.covariance = c;
  return d;
}

TrackerParams Kalman() {
  TrackerParams p;
  p.kind = TrackerKind::kKalman;
  return p;
}

TEST(TrackerParams, ValidationNamesTheField) {
  EXPECT_NO_THROW(ValidateTrackerParams(TrackerParams{}));
  TrackerParams p;
  p.belief_variance = -1.0;
  try {
    ValidateTrackerParams(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker.belief_variance must be > 0, got -1");
  }
  p = TrackerParams{};
  p.track_timeout_ns = 0;
  try {
    AgentTracker tracker(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker.track_timeout_ns must be > 0, got 0");
  }
  p = TrackerParams{};
  p.max_agents = 0;
  EXPECT_THROW(ValidateTrackerParams(p), std::invalid_argument);
  p = TrackerParams{};
  p.measurement_std = kNan;
  EXPECT_THROW(ValidateTrackerParams(p), std::invalid_argument);
  p = TrackerParams{};
  p.max_position = kInf;
  EXPECT_THROW(ValidateTrackerParams(p), std::invalid_argument);
}

TEST(RejectReason, StableNames) {
  EXPECT_STREQ(RejectReasonName(RejectReason::kNonFinitePosition), "non_finite_position");
  EXPECT_STREQ(RejectReasonName(RejectReason::kNonFiniteCovariance), "non_finite_covariance");
  EXPECT_STREQ(RejectReasonName(RejectReason::kCovarianceNotPositiveDefinite),
               "covariance_not_positive_definite");
  EXPECT_STREQ(RejectReasonName(RejectReason::kStampNotIncreasing), "stamp_not_increasing");
  EXPECT_STREQ(RejectReasonName(RejectReason::kTooManyAgents), "too_many_agents");
  EXPECT_STREQ(RejectReasonName(RejectReason::kDuplicateId), "duplicate_id");
  EXPECT_STREQ(RejectReasonName(RejectReason::kPositionOutOfRange), "position_out_of_range");
  EXPECT_STREQ(RejectReasonName(RejectReason::kFilterRejected), "filter_rejected");
  EXPECT_STREQ(RejectReasonName(static_cast<RejectReason>(kRejectReasonCount)), "unknown");
  EXPECT_STREQ(TrackerKindName(TrackerKind::kDirect), "direct");
  EXPECT_STREQ(TrackerKindName(TrackerKind::kKalman), "kalman");
}

// The numbers RunEpisode has always handed the planner (docs/ALGORITHM.md
// §5): mean = the detected position, covariance 0.05 I, velocity =
// (p_k - p_{k-1}) / 0.05 and zero at the first step. Compared with EXPECT_EQ:
// the same operations in the same order give the same bits.
TEST(AgentTrackerDirect, ReproducesTheEpisodeBeliefs) {
  const double dt = 0.05;
  AgentTracker tracker(TrackerParams{});
  std::vector<Eigen::Vector2d> previous;
  for (int k = 0; k < 6; ++k) {
    std::vector<Detection> batch;
    std::vector<Eigen::Vector2d> now;
    for (std::uint32_t id = 0; id < 3; ++id) {
      // Irregular, non-representable positions so that rounding shows.
      now.emplace_back(-1.2 + 0.137 * k * (id + 1) + 0.01 * std::sin(static_cast<double>(k + id)),
                       0.3 * id - 0.071 * k * k);
      batch.push_back(At(id, now.back().x(), now.back().y()));
    }
    const std::int64_t stamp = k * kStepNs;
    const TrackerUpdate u = tracker.Update(stamp, batch);
    EXPECT_EQ(u.accepted, 3);
    EXPECT_TRUE(u.rejected.empty());
    EXPECT_EQ(u.born,
              (k == 0 ? std::vector<std::uint32_t>{0, 1, 2} : std::vector<std::uint32_t>{}));
    const std::vector<TrackedBelief> beliefs = tracker.Beliefs(stamp);
    ASSERT_EQ(beliefs.size(), 3u);
    for (std::uint32_t id = 0; id < 3; ++id) {
      const TrackedBelief& b = beliefs[id];
      EXPECT_EQ(b.id, id);
      EXPECT_EQ(b.last_seen_ns, stamp);
      EXPECT_EQ(b.mean, now[id]);
      EXPECT_EQ(b.cov, Eigen::Matrix2d(0.05 * Eigen::Matrix2d::Identity()));
      const Eigen::Vector2d expected_velocity =
          k == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d((now[id] - previous[id]) / dt);
      EXPECT_EQ(b.velocity, expected_velocity) << "step " << k << " id " << id;
    }
    previous = now;
  }
}

// A missed detection: the velocity spans the two detections actually made.
TEST(AgentTrackerDirect, VelocityOverTheStampDifference) {
  AgentTracker tracker(TrackerParams{});
  ASSERT_EQ(tracker.Update(0, {At(7, 1.0, 2.0)}).accepted, 1);
  ASSERT_EQ(tracker.Update(kStepNs, {}).accepted, 0);
  ASSERT_EQ(tracker.Update(2 * kStepNs, {At(7, 1.3, 1.8)}).accepted, 1);
  const std::vector<TrackedBelief> b = tracker.Beliefs(2 * kStepNs);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].velocity,
            Eigen::Vector2d((Eigen::Vector2d(1.3, 1.8) - Eigen::Vector2d(1.0, 2.0)) / 0.1));
  // Direct beliefs are not predicted forward.
  EXPECT_EQ(tracker.Beliefs(3 * kStepNs)[0].mean, Eigen::Vector2d(1.3, 1.8));
}

// Kalman mode is the existing filter, one per track, bit for bit.
TEST(AgentTrackerKalman, SameBitsAsOneFilterPerTrack) {
  const TrackerParams p = Kalman();
  AgentTracker tracker(p);
  KalmanParams kp;
  kp.accel_noise_psd = p.accel_noise_psd;
  kp.measurement_variance = p.measurement_std * p.measurement_std;
  kp.initial_velocity_variance = p.initial_velocity_variance;
  kp.max_dt = 0.5;
  ConstantVelocityKalmanFilter f0(kp), f1(kp);
  const Eigen::Matrix2d r1 = (Eigen::Matrix2d() << 0.02, 0.005, 0.005, 0.03).finished();
  for (int k = 0; k < 10; ++k) {
    const std::int64_t t = k * kStepNs;
    const Detection d0 = At(0, 0.5 * k * 0.05 + 0.01 * std::cos(3.0 * k), -1.0);
    const Detection d1 = WithCovariance(At(1, 2.0, 1.0 - 0.02 * k), r1);
    ASSERT_EQ(tracker.Update(t, {d1, d0}).accepted, 2);
    if (k == 0) {
      ASSERT_EQ(
          f0.Initialize(d0.position, kp.measurement_variance * Eigen::Matrix2d::Identity(), t),
          KalmanStatus::kOk);
      ASSERT_EQ(f1.Initialize(d1.position, r1, t), KalmanStatus::kOk);
    } else {
      ASSERT_EQ(f0.Update(d0.position, t), KalmanStatus::kOk);
      ASSERT_EQ(f1.Update(d1.position, r1, t), KalmanStatus::kOk);
    }
  }
  const std::int64_t later = 9 * kStepNs + 20'000'000;
  const std::vector<TrackedBelief> b = tracker.Beliefs(later);
  ASSERT_EQ(b.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector4d mean;
    Eigen::Matrix4d cov;
    ASSERT_EQ((i == 0 ? f0 : f1).PredictAt(later, &mean, &cov), KalmanStatus::kOk);
    EXPECT_EQ(b[i].id, static_cast<std::uint32_t>(i));
    EXPECT_EQ(b[i].mean, mean.head<2>());
    EXPECT_EQ(b[i].velocity, mean.tail<2>());
    EXPECT_EQ(b[i].cov, Eigen::Matrix2d(cov.topLeftCorner<2, 2>()));
    EXPECT_EQ(b[i].last_seen_ns, 9 * kStepNs);
  }
}

// Manufactured solution: a target at constant velocity v = (1.2, -0.4) m/s
// from (-3, 2), detected exactly every 50 ms (default q = 1 m²/s³,
// R = 0.01 m²). On noise-free measurements the estimation error obeys
// e_k = (I - K_k H) F e_{k-1}, which the stable steady-state gain contracts
// geometrically: measured, the initial 1.26 m/s velocity error falls about
// tenfold every 10 steps, to 2e-11 m and 8e-10 m/s after 80 steps (4 s).
// The bounds below (1e-8 m, 1e-7 m/s) leave two orders of margin and still
// catch any modelling slip. The position variance must have settled strictly
// between 0 and R (measured 0.003768 m²).
TEST(AgentTrackerKalman, ConvergesOnAConstantVelocityTarget) {
  AgentTracker tracker(Kalman());
  const Eigen::Vector2d p0(-3.0, 2.0), v(1.2, -0.4);
  const int steps = 80;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = p0 + (k * 0.05) * v;
    ASSERT_EQ(tracker.Update(k * kStepNs, {At(4, p.x(), p.y())}).accepted, 1);
  }
  const std::int64_t now = steps * kStepNs;
  const std::vector<TrackedBelief> b = tracker.Beliefs(now);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_LT((b[0].mean - (p0 + (steps * 0.05) * v)).norm(), 1e-8);
  EXPECT_LT((b[0].velocity - v).norm(), 1e-7);
  EXPECT_LT(b[0].cov(0, 0), 0.01);
  EXPECT_GT(b[0].cov(0, 0), 0.0);
  // 100 ms later the belief is predicted along the velocity.
  const std::vector<TrackedBelief> ahead = tracker.Beliefs(now + 2 * kStepNs);
  EXPECT_LT((ahead[0].mean - (p0 + ((steps + 2) * 0.05) * v)).norm(), 1e-7);
  EXPECT_GT(ahead[0].cov(0, 0), b[0].cov(0, 0));
}

// Each per-detection reason, in a batch whose other detection is good and is
// kept. Both kinds share the checks.
struct BadCase {
  const char* name;
  Detection bad;
  RejectReason reason;
};

TEST(AgentTracker, EachBadDetectionIsRejectedAndTheGoodOnesKept) {
  const Eigen::Matrix2d asymmetric = (Eigen::Matrix2d() << 0.1, 0.01, 0.02, 0.1).finished();
  const Eigen::Matrix2d indefinite = (Eigen::Matrix2d() << 0.1, 0.2, 0.2, 0.1).finished();
  const Eigen::Matrix2d singular = (Eigen::Matrix2d() << 0.1, 0.1, 0.1, 0.1).finished();
  const std::vector<BadCase> cases = {
      {"nan position", At(1, kNan, 0.0), RejectReason::kNonFinitePosition},
      {"inf position", At(1, 0.0, -kInf), RejectReason::kNonFinitePosition},
      {"far position", At(1, 2e4, 0.0), RejectReason::kPositionOutOfRange},
      {"far position y", At(1, 0.0, -1.5e4), RejectReason::kPositionOutOfRange},
      {"nan covariance", WithCovariance(At(1, 0.0, 0.0), Eigen::Matrix2d::Constant(kNan)),
       RejectReason::kNonFiniteCovariance},
      {"asymmetric covariance", WithCovariance(At(1, 0.0, 0.0), asymmetric),
       RejectReason::kCovarianceNotPositiveDefinite},
      {"indefinite covariance", WithCovariance(At(1, 0.0, 0.0), indefinite),
       RejectReason::kCovarianceNotPositiveDefinite},
      {"singular covariance", WithCovariance(At(1, 0.0, 0.0), singular),
       RejectReason::kCovarianceNotPositiveDefinite},
      {"zero covariance", WithCovariance(At(1, 0.0, 0.0), Eigen::Matrix2d::Zero()),
       RejectReason::kCovarianceNotPositiveDefinite},
  };
  for (const TrackerKind kind : {TrackerKind::kDirect, TrackerKind::kKalman}) {
    for (const BadCase& c : cases) {
      SCOPED_TRACE(std::string(TrackerKindName(kind)) + ": " + c.name);
      TrackerParams p;
      p.kind = kind;
      AgentTracker tracker(p);
      const TrackerUpdate u = tracker.Update(kStepNs, {At(0, 1.0, 1.0), c.bad, At(2, 3.0, 3.0)});
      EXPECT_FALSE(u.batch_rejected);
      EXPECT_EQ(u.accepted, 2);
      ASSERT_EQ(u.rejected.size(), 1u);
      EXPECT_EQ(u.rejected[0].index, 1);
      EXPECT_EQ(u.rejected[0].id, 1u);
      EXPECT_EQ(u.rejected[0].reason, c.reason);
      EXPECT_EQ(u.rejected[0].message.rfind("id 1: ", 0), 0u) << u.rejected[0].message;
      EXPECT_EQ(u.born, (std::vector<std::uint32_t>{0, 2}));
      const std::vector<TrackedBelief> b = tracker.Beliefs(kStepNs);
      ASSERT_EQ(b.size(), 2u);
      EXPECT_EQ(b[0].id, 0u);
      EXPECT_EQ(b[1].id, 2u);
    }
  }
}

TEST(AgentTracker, DuplicateIdKeepsTheFirst) {
  AgentTracker tracker(TrackerParams{});
  const TrackerUpdate u = tracker.Update(0, {At(3, 1.0, 1.0), At(5, 2.0, 2.0), At(3, 9.0, 9.0)});
  EXPECT_EQ(u.accepted, 2);
  ASSERT_EQ(u.rejected.size(), 1u);
  EXPECT_EQ(u.rejected[0].reason, RejectReason::kDuplicateId);
  EXPECT_EQ(u.rejected[0].index, 2);
  const std::vector<TrackedBelief> b = tracker.Beliefs(0);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].mean, Eigen::Vector2d(1.0, 1.0));
}

// A Kalman update the filter itself refuses: the innovation of a 2e300 m jump
// overflows the normalised innovation squared (KalmanStatus::kNonFinite). The
// track keeps its state; the good detection of the batch is fused.
TEST(AgentTracker, FilterRefusalIsReportedAndChangesNothing) {
  TrackerParams p = Kalman();
  p.max_position = 1e301;
  AgentTracker tracker(p);
  ASSERT_EQ(tracker.Update(0, {At(0, 1e300, 0.0), At(1, 0.0, 0.0)}).accepted, 2);
  const std::vector<TrackedBelief> before = tracker.Beliefs(0);
  const TrackerUpdate u = tracker.Update(kStepNs, {At(0, -1e300, 0.0), At(1, 0.1, 0.0)});
  EXPECT_EQ(u.accepted, 1);
  ASSERT_EQ(u.rejected.size(), 1u);
  EXPECT_EQ(u.rejected[0].reason, RejectReason::kFilterRejected);
  EXPECT_NE(u.rejected[0].message.find("non_finite"), std::string::npos) << u.rejected[0].message;
  const std::vector<TrackedBelief> after = tracker.Beliefs(0);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].mean, before[0].mean);
  EXPECT_EQ(after[0].last_seen_ns, 0);
  EXPECT_EQ(after[1].last_seen_ns, kStepNs);
}

std::vector<TrackedBelief> Snapshot(const AgentTracker& t, std::int64_t stamp) {
  return t.Beliefs(stamp);
}

void ExpectSameBeliefs(const std::vector<TrackedBelief>& a, const std::vector<TrackedBelief>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].mean, b[i].mean);
    EXPECT_EQ(a[i].cov, b[i].cov);
    EXPECT_EQ(a[i].velocity, b[i].velocity);
    EXPECT_EQ(a[i].last_seen_ns, b[i].last_seen_ns);
  }
}

TEST(AgentTracker, StampNotIncreasingRejectsTheBatchAndChangesNothing) {
  for (const TrackerKind kind : {TrackerKind::kDirect, TrackerKind::kKalman}) {
    SCOPED_TRACE(TrackerKindName(kind));
    TrackerParams p;
    p.kind = kind;
    AgentTracker tracker(p);
    ASSERT_EQ(tracker.Update(0, {At(0, 0.0, 0.0)}).accepted, 1);
    ASSERT_EQ(tracker.Update(kStepNs, {At(0, 0.1, 0.0), At(1, 1.0, 1.0)}).accepted, 2);
    const auto before = Snapshot(tracker, kStepNs);
    for (const std::int64_t stamp : {kStepNs, kStepNs - 1, std::int64_t{0}, -kStepNs}) {
      const TrackerUpdate u = tracker.Update(stamp, {At(0, 5.0, 5.0), At(2, 1.0, 1.0)});
      EXPECT_TRUE(u.batch_rejected);
      EXPECT_EQ(u.batch_reason, RejectReason::kStampNotIncreasing);
      EXPECT_NE(u.batch_message.find("not after"), std::string::npos);
      EXPECT_EQ(u.accepted, 0);
      ASSERT_EQ(u.rejected.size(), 2u);
      EXPECT_EQ(u.rejected[1].reason, RejectReason::kStampNotIncreasing);
      EXPECT_TRUE(u.born.empty());
      EXPECT_TRUE(u.lost.empty());
      EXPECT_EQ(tracker.last_stamp_ns(), kStepNs);
      ExpectSameBeliefs(Snapshot(tracker, kStepNs), before);
    }
    // An empty batch with an old stamp is refused too.
    EXPECT_TRUE(tracker.Update(0, {}).batch_rejected);
    // The next increasing stamp is accepted.
    EXPECT_EQ(tracker.Update(2 * kStepNs, {At(0, 0.2, 0.0)}).accepted, 1);
  }
}

TEST(AgentTracker, TooManyAgentsRejectsTheBatchAndChangesNothing) {
  TrackerParams p;
  p.max_agents = 2;
  AgentTracker tracker(p);
  ASSERT_EQ(tracker.Update(0, {At(0, 0.0, 0.0), At(1, 1.0, 1.0)}).accepted, 2);
  const auto before = Snapshot(tracker, 0);
  const TrackerUpdate u =
      tracker.Update(kStepNs, {At(0, 0.1, 0.0), At(1, 1.0, 1.1), At(2, 2.0, 2.0)});
  EXPECT_TRUE(u.batch_rejected);
  EXPECT_EQ(u.batch_reason, RejectReason::kTooManyAgents);
  EXPECT_EQ(u.accepted, 0);
  EXPECT_EQ(u.rejected.size(), 3u);
  EXPECT_EQ(u.batch_message, "batch has 3 detections, more than max_agents 2");
  EXPECT_EQ(tracker.last_stamp_ns(), 0);
  ExpectSameBeliefs(Snapshot(tracker, 0), before);
  // The stamp was not consumed: a good batch at that stamp is accepted.
  EXPECT_EQ(tracker.Update(kStepNs, {At(0, 0.1, 0.0)}).accepted, 1);
}

TEST(AgentTracker, BirthAndLoss) {
  for (const TrackerKind kind : {TrackerKind::kDirect, TrackerKind::kKalman}) {
    SCOPED_TRACE(TrackerKindName(kind));
    TrackerParams p;
    p.kind = kind;
    p.track_timeout_ns = 3 * kStepNs;
    AgentTracker tracker(p);
    TrackerUpdate u = tracker.Update(0, {At(4, 0.0, 0.0), At(2, 1.0, 0.0)});
    EXPECT_EQ(u.born, (std::vector<std::uint32_t>{2, 4}));
    EXPECT_TRUE(u.lost.empty());
    // Id 4 keeps being detected; id 2 is not.
    for (int k = 1; k <= 3; ++k) {
      u = tracker.Update(k * kStepNs, {At(4, 0.01 * k, 0.0)});
      EXPECT_TRUE(u.born.empty());
      EXPECT_TRUE(u.lost.empty()) << "step " << k;  // 3 steps undetected is not more than 3
      EXPECT_EQ(tracker.track_count(), 2);
    }
    EXPECT_EQ(tracker.Beliefs(3 * kStepNs).size(), 2u);
    // Between Updates, Beliefs already leaves out a track that has timed out.
    EXPECT_EQ(tracker.Beliefs(3 * kStepNs + 1).size(), 1u);
    u = tracker.Update(4 * kStepNs, {At(4, 0.04, 0.0), At(9, 5.0, 5.0)});
    EXPECT_EQ(u.lost, (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(u.born, (std::vector<std::uint32_t>{9}));
    EXPECT_EQ(tracker.track_count(), 2);
    const std::vector<TrackedBelief> b = tracker.Beliefs(4 * kStepNs);
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(b[0].id, 4u);
    EXPECT_EQ(b[1].id, 9u);
    // A lost id that comes back is a new track: born again, velocity zero.
    u = tracker.Update(5 * kStepNs, {At(2, 3.0, 0.0)});
    EXPECT_EQ(u.born, (std::vector<std::uint32_t>{2}));
    const std::vector<TrackedBelief> again = tracker.Beliefs(5 * kStepNs);
    ASSERT_EQ(again.size(), 3u);
    EXPECT_EQ(again[0].id, 2u);
    EXPECT_EQ(again[0].velocity, Eigen::Vector2d::Zero());
    EXPECT_EQ(again[0].mean, Eigen::Vector2d(3.0, 0.0));
  }
}

}  // namespace
}  // namespace sigmaplan
