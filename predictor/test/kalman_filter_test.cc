#include "predictor/kalman_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

namespace sigmaplan {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The textbook discretised constant-velocity model, written out here
// independently of the filter so that a wrong F or Q in the filter makes the
// truth and the filter disagree.
Eigen::Matrix4d TruthTransition(double dt) {
  Eigen::Matrix4d F;
  F << 1, 0, dt, 0,  //
      0, 1, 0, dt,   //
      0, 0, 1, 0,    //
      0, 0, 0, 1;
  return F;
}

Eigen::Matrix4d TruthProcessNoise(double dt, double q) {
  const double a = dt * dt * dt / 3.0;
  const double b = dt * dt / 2.0;
  Eigen::Matrix4d Q;
  Q << a, 0, b, 0,  //
      0, a, 0, b,   //
      b, 0, dt, 0,  //
      0, b, 0, dt;
  return q * Q;
}

// A sample of N(0, L L') from standard normals.
template <int N>
Eigen::Matrix<double, N, 1> Gaussian(std::mt19937_64& rng, const Eigen::Matrix<double, N, N>& L) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, 1> w;
  for (int i = 0; i < N; ++i) w(i) = normal(rng);
  return L * w;
}

// Wilson–Hilferty approximation of the chi-square quantile with k degrees of
// freedom at the standard-normal quantile z: k (1 - 2/(9k) + z sqrt(2/(9k)))³.
double ChiSquareQuantileWilsonHilferty(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  const double t = 1.0 - c + z * std::sqrt(c);
  return k * t * t * t;
}

// Standard-normal quantile at 0.995 (two-sided 99%).
constexpr double kZ995 = 2.5758293035489004;

double Nees(const Eigen::Vector4d& error, const Eigen::Matrix4d& P) {
  return error.dot(P.llt().solve(error));
}

// --- 1. Convergence on a constant-velocity track ---------------------------

TEST(ConstantVelocityKalmanFilter, ConvergesOnConstantVelocityTrack) {
  constexpr std::uint64_t kSeed = 0x5eed0001;
  std::cout << "[ seed ] ConvergesOnConstantVelocityTrack seed = " << kSeed << "\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);

  constexpr double kDt = 0.05;           // [s]
  constexpr std::int64_t kDtNs = 50'000'000;
  constexpr int kSteps = 400;
  constexpr double kNoiseStd = 0.1;      // [m]
  const Eigen::Vector2d velocity(1.0, -0.5);  // [m/s]
  const Eigen::Matrix2d R = kNoiseStd * kNoiseStd * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d L = R.llt().matrixL();

  KalmanParams params;
  params.accel_noise_psd = 0.1;  // [m²/s³]: a gently manoeuvring person
  params.measurement_variance = kNoiseStd * kNoiseStd;
  ConstantVelocityKalmanFilter filter(params);

  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  ASSERT_EQ(filter.Initialize(position + Gaussian<2>(rng, L), R, 0), KalmanStatus::kOk);
  for (int k = 1; k <= kSteps; ++k) {
    position += kDt * velocity;
    const KalmanStatus status = filter.Update(position + Gaussian<2>(rng, L), k * kDtNs);
    ASSERT_EQ(status, KalmanStatus::kOk) << StatusName(status) << " at step " << k;
  }

  const Eigen::Vector4d& x = filter.mean();
  const Eigen::Matrix4d& P = filter.covariance();
  EXPECT_EQ(filter.time_ns(), kSteps * kDtNs);
  EXPECT_TRUE(P == P.transpose()) << "covariance not exactly symmetric";

  // Tolerance: each component of the error within 4 standard deviations of
  // the filter's own covariance (a false failure has probability < 3e-4 for
  // the four components; the seed is fixed anyway).
  constexpr double kSigmas = 4.0;
  const double pos_std = std::sqrt(std::max(P(0, 0), P(1, 1)));  // [m]
  const double vel_std = std::sqrt(std::max(P(2, 2), P(3, 3)));  // [m/s]
  const double pos_tol = kSigmas * pos_std;                       // [m]
  const double vel_tol = kSigmas * vel_std;                       // [m/s]
  // Convergence itself, so that a filter with a bloated covariance cannot
  // pass: the position std must be well below one detection's (0.1 m) and
  // the velocity std far below the prior's (2 m/s). The steady state of this
  // model is about 0.048 m and 0.19 m/s.
  constexpr double kMaxPositionStd = 0.06;  // [m]
  constexpr double kMaxVelocityStd = 0.25;  // [m/s]
  EXPECT_LT(pos_std, kMaxPositionStd);
  EXPECT_LT(vel_std, kMaxVelocityStd);

  const Eigen::Vector2d position_error = x.head<2>() - position;
  const Eigen::Vector2d velocity_error = x.tail<2>() - velocity;
  std::cout << "[ info ] final position error " << position_error.norm() << " m (x "
            << position_error.x() << ", y " << position_error.y() << "), tolerance "
            << pos_tol << " m\n"
            << "[ info ] final velocity error " << velocity_error.norm() << " m/s (x "
            << velocity_error.x() << ", y " << velocity_error.y() << "), tolerance "
            << vel_tol << " m/s\n";
  EXPECT_LT(position_error.cwiseAbs().maxCoeff(), pos_tol);
  EXPECT_LT(velocity_error.cwiseAbs().maxCoeff(), vel_tol);
}

// --- 2. Covariance consistency (NEES / NIS) --------------------------------

TEST(ConstantVelocityKalmanFilter, NeesIsChiSquareConsistent) {
  constexpr std::uint64_t kBaseSeed = 0x5eed0002;
  std::cout << "[ seed ] NeesIsChiSquareConsistent base seed = " << kBaseSeed
            << " (run i uses seed_seq{base, i})\n";
  SCOPED_TRACE("base seed = " + std::to_string(kBaseSeed));

  constexpr int kRuns = 200;
  constexpr int kSteps = 400;
  const std::vector<int> check_steps = {1, 5, 20, 50, 100, 200, 400};

  KalmanParams params;
  params.accel_noise_psd = 0.5;            // [m²/s³], same in truth and filter
  params.initial_velocity_variance = 4.0;  // [m²/s²], truth v0 drawn from it
  params.max_dt = 1.0;                     // [s]
  // Besides the filtered NEES, the NEES of PredictAt this far ahead: over a
  // long horizon the position terms of Q (dt³/3, dt²/2) dominate, which the
  // 20-100 ms update steps barely exercise.
  constexpr std::int64_t kHorizonNs = 1'000'000'000;  // = max_dt
  const double horizon = static_cast<double>(kHorizonNs) * 1e-9;  // [s]
  const Eigen::Matrix4d L_Q_horizon =
      TruthProcessNoise(horizon, params.accel_noise_psd).llt().matrixL();
  // A strongly correlated (rho = 0.85), anisotropic R passed with every
  // update, so that a filter mishandling its off-diagonal fails.
  Eigen::Matrix2d R;
  R << 0.010, 0.012,  //
      0.012, 0.020;
  const Eigen::Matrix2d L_R = R.llt().matrixL();
  const Eigen::Matrix2d L_v0 =
      std::sqrt(params.initial_velocity_variance) * Eigen::Matrix2d::Identity();

  std::vector<double> nees_sum(check_steps.size(), 0.0);
  std::vector<double> nis_sum(check_steps.size(), 0.0);
  std::vector<double> predicted_nees_sum(check_steps.size(), 0.0);
  for (int run = 0; run < kRuns; ++run) {
    std::seed_seq seq{kBaseSeed, static_cast<std::uint64_t>(run)};
    std::mt19937_64 rng(seq);
    // A separate stream for the predicted futures of the truth.
    std::seed_seq future_seq{kBaseSeed, static_cast<std::uint64_t>(run), std::uint64_t{1}};
    std::mt19937_64 future_rng(future_seq);
    // Irregular sampling: dt uniform in [20, 100] ms, so Q(dt) is exercised
    // at many step lengths.
    std::uniform_int_distribution<std::int64_t> dt_ns(20'000'000, 100'000'000);

    // Truth: x0 with velocity from the filter's prior, so the initial
    // covariance blkdiag(R, v0 I) is exact; then x_{k+1} = F x_k + w_k.
    Eigen::Vector4d truth;
    truth << 3.0, -2.0, Gaussian<2>(rng, L_v0);
    ConstantVelocityKalmanFilter filter(params);
    std::int64_t t_ns = 0;
    ASSERT_EQ(filter.Initialize(truth.head<2>() + Gaussian<2>(rng, L_R), R, t_ns),
              KalmanStatus::kOk);

    std::size_t next_check = 0;
    for (int k = 1; k <= kSteps; ++k) {
      const std::int64_t step_ns = dt_ns(rng);
      const double dt = static_cast<double>(step_ns) * 1e-9;
      t_ns += step_ns;
      const Eigen::Matrix4d L_Q = TruthProcessNoise(dt, params.accel_noise_psd).llt().matrixL();
      truth = TruthTransition(dt) * truth + Gaussian<4>(rng, L_Q);
      const KalmanStatus status =
          filter.Update(truth.head<2>() + Gaussian<2>(rng, L_R), R, t_ns);
      ASSERT_EQ(status, KalmanStatus::kOk) << StatusName(status);
      if (next_check < check_steps.size() && k == check_steps[next_check]) {
        nees_sum[next_check] += Nees(filter.mean() - truth, filter.covariance());
        nis_sum[next_check] += filter.last_nis();
        const Eigen::Vector4d future =
            TruthTransition(horizon) * truth + Gaussian<4>(future_rng, L_Q_horizon);
        Eigen::Vector4d predicted_mean;
        Eigen::Matrix4d predicted_cov;
        ASSERT_EQ(filter.PredictAt(t_ns + kHorizonNs, &predicted_mean, &predicted_cov),
                  KalmanStatus::kOk);
        predicted_nees_sum[next_check] += Nees(predicted_mean - future, predicted_cov);
        ++next_check;
      }
    }
  }

  // The sum over N runs of a consistent filter's NEES (4 dof) is chi-square
  // with 4N dof (filtered or predicted), so the average NEES lies in [chi2(0.005; 4N), chi2(0.995;
  // 4N)] / N with probability 99%; likewise the NIS (2 dof) with 2N. The
  // quantiles use the Wilson–Hilferty approximation (accurate to < 0.1% at
  // these dof).
  const double nees_lo = ChiSquareQuantileWilsonHilferty(4.0 * kRuns, -kZ995) / kRuns;
  const double nees_hi = ChiSquareQuantileWilsonHilferty(4.0 * kRuns, kZ995) / kRuns;
  const double nis_lo = ChiSquareQuantileWilsonHilferty(2.0 * kRuns, -kZ995) / kRuns;
  const double nis_hi = ChiSquareQuantileWilsonHilferty(2.0 * kRuns, kZ995) / kRuns;
  std::cout << "[ info ] NEES 99% bounds [" << nees_lo << ", " << nees_hi << "], NIS 99% bounds ["
            << nis_lo << ", " << nis_hi << "], N = " << kRuns << "\n";
  for (std::size_t i = 0; i < check_steps.size(); ++i) {
    const double nees = nees_sum[i] / kRuns;
    const double nis = nis_sum[i] / kRuns;
    const double predicted_nees = predicted_nees_sum[i] / kRuns;
    std::cout << "[ info ] step " << check_steps[i] << ": average NEES " << nees
              << ", average NIS " << nis << ", average NEES 1 s ahead " << predicted_nees
              << "\n";
    EXPECT_GT(predicted_nees, nees_lo) << "step " << check_steps[i];
    EXPECT_LT(predicted_nees, nees_hi) << "step " << check_steps[i];
    EXPECT_GT(nees, nees_lo) << "step " << check_steps[i];
    EXPECT_LT(nees, nees_hi) << "step " << check_steps[i];
    EXPECT_GT(nis, nis_lo) << "step " << check_steps[i];
    EXPECT_LT(nis, nis_hi) << "step " << check_steps[i];
  }
}

// --- 3. Bad inputs ---------------------------------------------------------

struct Snapshot {
  Eigen::Vector4d mean;
  Eigen::Matrix4d cov;
  std::int64_t time_ns;
  bool initialized;
  double nis;
};

Snapshot Take(const ConstantVelocityKalmanFilter& filter) {
  return {filter.mean(), filter.covariance(), filter.time_ns(), filter.initialized(),
          filter.last_nis()};
}

// Bitwise-identical state (NaN last_nis compares equal to NaN).
void ExpectUnchanged(const Snapshot& before, const ConstantVelocityKalmanFilter& filter) {
  EXPECT_TRUE(filter.mean() == before.mean);
  EXPECT_TRUE(filter.covariance() == before.cov);
  EXPECT_EQ(filter.time_ns(), before.time_ns);
  EXPECT_EQ(filter.initialized(), before.initialized);
  if (std::isnan(before.nis)) {
    EXPECT_TRUE(std::isnan(filter.last_nis()));
  } else {
    EXPECT_EQ(filter.last_nis(), before.nis);
  }
}

// A filter with a few updates behind it (non-trivial mean and covariance).
ConstantVelocityKalmanFilter TrackedFilter() {
  ConstantVelocityKalmanFilter filter(KalmanParams{});
  const Eigen::Matrix2d R = 0.01 * Eigen::Matrix2d::Identity();
  EXPECT_EQ(filter.Initialize(Eigen::Vector2d(1.0, 2.0), R, kNsPerSecond), KalmanStatus::kOk);
  for (int k = 1; k <= 5; ++k) {
    const std::int64_t t_ns = kNsPerSecond + k * 100'000'000;
    EXPECT_EQ(filter.Update(Eigen::Vector2d(1.0 + 0.1 * k, 2.0 - 0.05 * k), R, t_ns),
              KalmanStatus::kOk);
  }
  return filter;
}

TEST(ConstantVelocityKalmanFilter, BadInputsReturnTheirStatusAndLeaveStateUnchanged) {
  ConstantVelocityKalmanFilter filter = TrackedFilter();
  const Snapshot before = Take(filter);
  const std::int64_t t_next = before.time_ns + 100'000'000;
  const Eigen::Vector2d z(1.7, 1.7);
  const Eigen::Matrix2d R = 0.01 * Eigen::Matrix2d::Identity();

  struct Case {
    const char* what;
    Eigen::Vector2d z;
    Eigen::Matrix2d R;
    std::int64_t t_ns;
    KalmanStatus expected;
  };
  Eigen::Matrix2d R_inf = R;
  R_inf(1, 1) = kInf;
  Eigen::Matrix2d R_nan = R;
  R_nan(0, 1) = kNan;
  Eigen::Matrix2d R_indefinite;
  R_indefinite << 0.01, 0.0, 0.0, -0.01;
  Eigen::Matrix2d R_singular;
  R_singular << 0.01, 0.01, 0.01, 0.01;
  Eigen::Matrix2d R_asymmetric;  // PD lower triangle, but not symmetric
  R_asymmetric << 0.01, 0.005, 0.0, 0.01;
  const std::vector<Case> cases = {
      {"NaN in z", Eigen::Vector2d(kNan, 1.7), R, t_next, KalmanStatus::kNonFinite},
      {"inf in z", Eigen::Vector2d(1.7, -kInf), R, t_next, KalmanStatus::kNonFinite},
      {"inf in R", z, R_inf, t_next, KalmanStatus::kNonFinite},
      {"NaN in R", z, R_nan, t_next, KalmanStatus::kNonFinite},
      {"indefinite R", z, R_indefinite, t_next, KalmanStatus::kNotPositiveDefinite},
      {"singular R", z, R_singular, t_next, KalmanStatus::kNotPositiveDefinite},
      {"zero R", z, Eigen::Matrix2d::Zero(), t_next, KalmanStatus::kNotPositiveDefinite},
      {"asymmetric R", z, R_asymmetric, t_next, KalmanStatus::kNotPositiveDefinite},
      {"time backwards", z, R, before.time_ns - 1, KalmanStatus::kTimeWentBackwards},
      {"gap too long", z, R, before.time_ns + kNsPerSecond + 1, KalmanStatus::kGapTooLong},
      {"huge gap (int64 range)", z, R, std::numeric_limits<std::int64_t>::max(),
       KalmanStatus::kGapTooLong},
      {"overflowing z", Eigen::Vector2d(1e308, -1e308), 1e300 * Eigen::Matrix2d::Identity(),
       t_next, KalmanStatus::kNonFinite},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    // Each case on a fresh copy so that one failure does not cascade.
    ConstantVelocityKalmanFilter copy = filter;
    EXPECT_EQ(copy.Update(c.z, c.R, c.t_ns), c.expected);
    ExpectUnchanged(before, copy);
  }
  // The default-R overload validates z and time the same way.
  EXPECT_EQ(filter.Update(Eigen::Vector2d(kNan, 0.0), t_next), KalmanStatus::kNonFinite);
  EXPECT_EQ(filter.Update(z, before.time_ns - 1), KalmanStatus::kTimeWentBackwards);
  ExpectUnchanged(before, filter);

  // PredictAt errors leave the outputs alone too.
  Eigen::Vector4d mean = Eigen::Vector4d::Constant(7.0);
  Eigen::Matrix4d cov = Eigen::Matrix4d::Constant(7.0);
  EXPECT_EQ(filter.PredictAt(before.time_ns - 1, &mean, &cov), KalmanStatus::kTimeWentBackwards);
  EXPECT_EQ(filter.PredictAt(before.time_ns + 2 * kNsPerSecond, &mean, &cov),
            KalmanStatus::kGapTooLong);
  EXPECT_TRUE(mean == Eigen::Vector4d::Constant(7.0));
  EXPECT_TRUE(cov == Eigen::Matrix4d::Constant(7.0));

  // Bad Initialize inputs are rejected without touching the track.
  EXPECT_EQ(filter.Initialize(Eigen::Vector2d(kNan, 0.0), R, 0), KalmanStatus::kNonFinite);
  EXPECT_EQ(filter.Initialize(z, R_indefinite, 0), KalmanStatus::kNotPositiveDefinite);
  ExpectUnchanged(before, filter);

  // The state is intact: a good update still succeeds and moves it; a gap
  // too long is recovered from by restarting the track.
  EXPECT_EQ(filter.Update(z, R, t_next), KalmanStatus::kOk);
  EXPECT_EQ(filter.time_ns(), t_next);
  EXPECT_FALSE(filter.mean() == before.mean);
  EXPECT_TRUE(std::isfinite(filter.last_nis()));
  const std::int64_t t_late = t_next + 5 * kNsPerSecond;
  EXPECT_EQ(filter.Update(z, R, t_late), KalmanStatus::kGapTooLong);
  EXPECT_EQ(filter.Initialize(z, R, t_late), KalmanStatus::kOk);
  EXPECT_EQ(filter.time_ns(), t_late);
  EXPECT_TRUE(std::isnan(filter.last_nis()));
}

TEST(ConstantVelocityKalmanFilter, UpdateBeforeInitializeIsRejected) {
  ConstantVelocityKalmanFilter filter(KalmanParams{});
  const Snapshot before = Take(filter);
  EXPECT_FALSE(before.initialized);
  const Eigen::Matrix2d R = 0.01 * Eigen::Matrix2d::Identity();
  EXPECT_EQ(filter.Update(Eigen::Vector2d(1.0, 1.0), R, 0), KalmanStatus::kNotInitialized);
  EXPECT_EQ(filter.Update(Eigen::Vector2d(1.0, 1.0), 0), KalmanStatus::kNotInitialized);
  // Not initialized takes precedence over a bad measurement.
  EXPECT_EQ(filter.Update(Eigen::Vector2d(kNan, 1.0), R, 0), KalmanStatus::kNotInitialized);
  Eigen::Vector4d mean = Eigen::Vector4d::Constant(7.0);
  EXPECT_EQ(filter.PredictAt(0, &mean, nullptr), KalmanStatus::kNotInitialized);
  EXPECT_TRUE(mean == Eigen::Vector4d::Constant(7.0));
  ExpectUnchanged(before, filter);
}

TEST(ConstantVelocityKalmanFilter, StatusNamesAreDistinct) {
  EXPECT_STREQ(StatusName(KalmanStatus::kOk), "ok");
  EXPECT_STREQ(StatusName(KalmanStatus::kNotInitialized), "not_initialized");
  EXPECT_STREQ(StatusName(KalmanStatus::kNonFinite), "non_finite");
  EXPECT_STREQ(StatusName(KalmanStatus::kNotPositiveDefinite), "not_positive_definite");
  EXPECT_STREQ(StatusName(KalmanStatus::kTimeWentBackwards), "time_went_backwards");
  EXPECT_STREQ(StatusName(KalmanStatus::kGapTooLong), "gap_too_long");
}

// --- 4. Bad params ---------------------------------------------------------

TEST(ConstantVelocityKalmanFilter, BadParamsThrowNamingTheField) {
  struct Case {
    const char* field;
    double KalmanParams::*member;
  };
  const std::vector<Case> fields = {
      {"accel_noise_psd", &KalmanParams::accel_noise_psd},
      {"measurement_variance", &KalmanParams::measurement_variance},
      {"initial_velocity_variance", &KalmanParams::initial_velocity_variance},
      {"max_dt", &KalmanParams::max_dt},
  };
  for (const Case& c : fields) {
    for (const double bad : {-3.0, 0.0, kNan, kInf}) {
      SCOPED_TRACE(std::string(c.field) + " = " + std::to_string(bad));
      KalmanParams params;
      params.*(c.member) = bad;
      try {
        ConstantVelocityKalmanFilter filter(params);
        ADD_FAILURE() << "no exception";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      }
    }
  }
  KalmanParams params;
  params.accel_noise_psd = -3.0;
  try {
    ConstantVelocityKalmanFilter filter(params);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "accel_noise_psd must be > 0, got -3");
  }
  EXPECT_NO_THROW(ConstantVelocityKalmanFilter filter(KalmanParams{}));
}

// --- 5. PredictAt ----------------------------------------------------------

TEST(ConstantVelocityKalmanFilter, PredictAtDoesNotModifyTheFilter) {
  ConstantVelocityKalmanFilter filter = TrackedFilter();
  const Snapshot before = Take(filter);
  const ConstantVelocityKalmanFilter& const_filter = filter;

  // Several predictions, at increasing and decreasing horizons.
  const std::vector<std::int64_t> horizons_ns = {300'000'000, 0, 1'000'000'000, 10'000'000};
  for (const std::int64_t horizon_ns : horizons_ns) {
    SCOPED_TRACE("horizon " + std::to_string(horizon_ns) + " ns");
    Eigen::Vector4d mean;
    Eigen::Matrix4d cov;
    ASSERT_EQ(const_filter.PredictAt(before.time_ns + horizon_ns, &mean, &cov),
              KalmanStatus::kOk);
    ExpectUnchanged(before, filter);

    // And the prediction is the CV model's: F x, F P F' + Q.
    const double dt = static_cast<double>(horizon_ns) * 1e-9;
    const Eigen::Matrix4d F = TruthTransition(dt);
    const Eigen::Matrix4d expected_cov =
        F * before.cov * F.transpose() +
        TruthProcessNoise(dt, filter.params().accel_noise_psd);
    EXPECT_TRUE(mean.isApprox(F * before.mean, 1e-12));
    EXPECT_TRUE(cov.isApprox(expected_cov, 1e-12));
    EXPECT_TRUE(cov == cov.transpose());
    if (horizon_ns == 0) {
      EXPECT_TRUE(mean == before.mean);
    }
  }
  // Null outputs are allowed.
  EXPECT_EQ(const_filter.PredictAt(before.time_ns + 1, nullptr, nullptr), KalmanStatus::kOk);
  ExpectUnchanged(before, filter);
}

// One update against the textbook (non-Joseph) Kalman equations written out
// here: the gain, mean, covariance and NIS. The statistical tests cannot see
// a suboptimal gain (the Joseph form keeps the covariance honest for any K).
TEST(ConstantVelocityKalmanFilter, UpdateMatchesTextbookEquations) {
  ConstantVelocityKalmanFilter filter = TrackedFilter();
  const Eigen::Vector4d x0 = filter.mean();
  const Eigen::Matrix4d P0 = filter.covariance();
  const std::int64_t step_ns = 70'000'000;
  const double dt = static_cast<double>(step_ns) * 1e-9;
  Eigen::Matrix2d R;
  R << 0.02, -0.01,  //
      -0.01, 0.03;
  const Eigen::Vector2d z(1.9, 1.6);

  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Matrix4d F = TruthTransition(dt);
  const Eigen::Vector4d x_pred = F * x0;
  const Eigen::Matrix4d P_pred =
      F * P0 * F.transpose() + TruthProcessNoise(dt, filter.params().accel_noise_psd);
  const Eigen::Matrix2d S = H * P_pred * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = P_pred * H.transpose() * S.inverse();
  const Eigen::Vector2d y = z - H * x_pred;
  const Eigen::Vector4d x_expected = x_pred + K * y;
  const Eigen::Matrix4d P_expected = (Eigen::Matrix4d::Identity() - K * H) * P_pred;
  const double nis_expected = y.dot(S.inverse() * y);

  ASSERT_EQ(filter.Update(z, R, filter.time_ns() + step_ns), KalmanStatus::kOk);
  EXPECT_TRUE(filter.mean().isApprox(x_expected, 1e-12))
      << filter.mean().transpose() << " vs " << x_expected.transpose();
  EXPECT_TRUE(filter.covariance().isApprox(P_expected, 1e-10));
  EXPECT_NEAR(filter.last_nis(), nis_expected, 1e-12 * nis_expected);
  EXPECT_GT(nis_expected, 0.1);  // the measurement is informative, not a no-op
}

TEST(ConstantVelocityKalmanFilter, DefaultMeasurementVarianceOverload) {
  KalmanParams params;
  params.measurement_variance = 0.04;
  ConstantVelocityKalmanFilter a(params);
  ConstantVelocityKalmanFilter b(params);
  const Eigen::Matrix2d R = 0.04 * Eigen::Matrix2d::Identity();
  ASSERT_EQ(a.Initialize(Eigen::Vector2d(0.0, 0.0), R, 0), KalmanStatus::kOk);
  ASSERT_EQ(b.Initialize(Eigen::Vector2d(0.0, 0.0), R, 0), KalmanStatus::kOk);
  ASSERT_EQ(a.Update(Eigen::Vector2d(0.1, -0.05), 100'000'000), KalmanStatus::kOk);
  ASSERT_EQ(b.Update(Eigen::Vector2d(0.1, -0.05), R, 100'000'000), KalmanStatus::kOk);
  EXPECT_TRUE(a.mean() == b.mean());
  EXPECT_TRUE(a.covariance() == b.covariance());
  EXPECT_EQ(a.last_nis(), b.last_nis());
}

TEST(ConstantVelocityKalmanFilter, ProcessNoiseMatchesTheCvModel) {
  for (const double dt : {0.0, 0.01, 0.05, 0.5, 1.0}) {
    EXPECT_TRUE(ConstantVelocityProcessNoise(dt, 0.7).isApprox(TruthProcessNoise(dt, 0.7), 1e-15));
    EXPECT_TRUE(ConstantVelocityTransition(dt) == TruthTransition(dt));
  }
  EXPECT_TRUE(ConstantVelocityProcessNoise(0.0, 0.7) == Eigen::Matrix4d::Zero());
}

}  // namespace
}  // namespace sigmaplan
