#include "predictor/kalman_filter.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace sigmaplan {
namespace {

// Largest accepted |R(0,1) - R(1,0)|, relative to the largest |R(i,j)|.
constexpr double kSymmetryTolerance = 1e-9;

// Smallest accepted squared Cholesky pivot of R, relative to its largest
// diagonal entry (roughly a bound of 1e12 on the condition number).
constexpr double kMinRelativePivot = 1e-12;

constexpr double kNanosecondsToSeconds = 1e-9;

void RequirePositive(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << name << (std::isfinite(value) ? " must be > 0, got " : " must be finite, got ")
          << value;
  throw std::invalid_argument(message.str());
}

// A measurement covariance R is accepted if it is finite, symmetric to
// within kSymmetryTolerance and its symmetric part has a Cholesky factor
// whose pivots are not negligible (kMinRelativePivot).
KalmanStatus CheckMeasurement(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  if (!z.allFinite() || !R.allFinite()) return KalmanStatus::kNonFinite;
  const double scale = R.cwiseAbs().maxCoeff();
  if (std::abs(R(0, 1) - R(1, 0)) > kSymmetryTolerance * scale) {
    return KalmanStatus::kNotPositiveDefinite;
  }
  const Eigen::Matrix2d symmetric = 0.5 * (R + R.transpose());
  const Eigen::LLT<Eigen::Matrix2d> llt(symmetric);
  if (llt.info() != Eigen::Success) return KalmanStatus::kNotPositiveDefinite;
  // LLT accepts any positive pivot, so a singular R can pass on rounding;
  // require every squared pivot to be a non-negligible fraction of the
  // largest diagonal entry.
  const double min_pivot_sq = llt.matrixLLT().diagonal().array().square().minCoeff();
  if (!(min_pivot_sq > kMinRelativePivot * symmetric.diagonal().maxCoeff())) {
    return KalmanStatus::kNotPositiveDefinite;
  }
  return KalmanStatus::kOk;
}

// Exactly symmetric (floating-point addition commutes).
Eigen::Matrix4d Symmetrized(const Eigen::Matrix4d& P) { return 0.5 * (P + P.transpose()); }

}  // namespace

void ValidateKalmanParams(const KalmanParams& params) {
  RequirePositive("accel_noise_psd", params.accel_noise_psd);
  RequirePositive("measurement_variance", params.measurement_variance);
  RequirePositive("initial_velocity_variance", params.initial_velocity_variance);
  RequirePositive("max_dt", params.max_dt);
}

const char* StatusName(KalmanStatus status) {
  switch (status) {
    case KalmanStatus::kOk:
      return "ok";
    case KalmanStatus::kNotInitialized:
      return "not_initialized";
    case KalmanStatus::kNonFinite:
      return "non_finite";
    case KalmanStatus::kNotPositiveDefinite:
      return "not_positive_definite";
    case KalmanStatus::kTimeWentBackwards:
      return "time_went_backwards";
    case KalmanStatus::kGapTooLong:
      return "gap_too_long";
  }
  return "unknown";
}

Eigen::Matrix4d ConstantVelocityTransition(double dt) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = dt;
  F(1, 3) = dt;
  return F;
}

Eigen::Matrix4d ConstantVelocityProcessNoise(double dt, double accel_noise_psd) {
  const double q = accel_noise_psd;
  const double pp = q * dt * dt * dt / 3.0;  // [m²]
  const double pv = q * dt * dt / 2.0;       // [m²/s]
  const double vv = q * dt;                  // [m²/s²]
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    const int p = axis;
    const int v = axis + 2;
    Q(p, p) = pp;
    Q(p, v) = pv;
    Q(v, p) = pv;
    Q(v, v) = vv;
  }
  return Q;
}

ConstantVelocityKalmanFilter::ConstantVelocityKalmanFilter(const KalmanParams& params)
    : params_(params) {
  ValidateKalmanParams(params_);
}

KalmanStatus ConstantVelocityKalmanFilter::Initialize(const Eigen::Vector2d& z,
                                                      const Eigen::Matrix2d& R,
                                                      std::int64_t t_ns) {
  const Status status = CheckMeasurement(z, R);
  if (status != Status::kOk) return status;
  mean_.head<2>() = z;
  mean_.tail<2>().setZero();
  cov_.setZero();
  cov_.topLeftCorner<2, 2>() = 0.5 * (R + R.transpose());
  cov_.bottomRightCorner<2, 2>() =
      params_.initial_velocity_variance * Eigen::Matrix2d::Identity();
  time_ns_ = t_ns;
  initialized_ = true;
  last_nis_ = std::numeric_limits<double>::quiet_NaN();
  return Status::kOk;
}

KalmanStatus ConstantVelocityKalmanFilter::CheckTime(std::int64_t t_ns, double* dt) const {
  if (!initialized_) return Status::kNotInitialized;
  if (t_ns < time_ns_) return Status::kTimeWentBackwards;
  // t_ns >= time_ns_, so the unsigned difference is exact even where the
  // signed one would overflow.
  const std::uint64_t gap_ns =
      static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(time_ns_);
  const double gap = static_cast<double>(gap_ns) * kNanosecondsToSeconds;
  if (gap > params_.max_dt) return Status::kGapTooLong;
  *dt = gap;
  return Status::kOk;
}

KalmanStatus ConstantVelocityKalmanFilter::PredictAt(std::int64_t t_ns, Eigen::Vector4d* mean,
                                                     Eigen::Matrix4d* cov) const {
  double dt = 0.0;
  const Status status = CheckTime(t_ns, &dt);
  if (status != Status::kOk) return status;
  const Eigen::Matrix4d F = ConstantVelocityTransition(dt);
  if (mean != nullptr) *mean = F * mean_;
  if (cov != nullptr) {
    *cov = Symmetrized(F * cov_ * F.transpose() +
                       ConstantVelocityProcessNoise(dt, params_.accel_noise_psd));
  }
  return Status::kOk;
}

KalmanStatus ConstantVelocityKalmanFilter::Update(const Eigen::Vector2d& z, std::int64_t t_ns) {
  return Update(z, params_.measurement_variance * Eigen::Matrix2d::Identity(), t_ns);
}

KalmanStatus ConstantVelocityKalmanFilter::Update(const Eigen::Vector2d& z,
                                                  const Eigen::Matrix2d& R,
                                                  std::int64_t t_ns) {
  if (!initialized_) return Status::kNotInitialized;
  Status status = CheckMeasurement(z, R);
  if (status != Status::kOk) return status;

  Eigen::Vector4d x_pred;
  Eigen::Matrix4d P_pred;
  status = PredictAt(t_ns, &x_pred, &P_pred);
  if (status != Status::kOk) return status;

  // H = [I 0], so H P = top rows of P and H P H' = its top-left block.
  const Eigen::Matrix2d R_sym = 0.5 * (R + R.transpose());
  const Eigen::Matrix2d S = P_pred.topLeftCorner<2, 2>() + R_sym;
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (S_llt.info() != Eigen::Success) return Status::kNotPositiveDefinite;

  const Eigen::Vector2d innovation = z - x_pred.head<2>();
  // K = P H' S⁻¹ = (S⁻¹ H P)' since S and P are symmetric.
  const Eigen::Matrix<double, 4, 2> K =
      S_llt.solve(P_pred.topRows<2>()).transpose();
  const double nis = innovation.dot(S_llt.solve(innovation));

  // Joseph form: P = (I - K H) P_pred (I - K H)' + K R K'.
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  A.leftCols<2>() -= K;
  const Eigen::Vector4d x_new = x_pred + K * innovation;
  const Eigen::Matrix4d P_new =
      Symmetrized(A * P_pred * A.transpose() + K * R_sym * K.transpose());

  if (!x_new.allFinite() || !P_new.allFinite() || !std::isfinite(nis)) {
    return Status::kNonFinite;
  }
  mean_ = x_new;
  cov_ = P_new;
  time_ns_ = t_ns;
  last_nis_ = nis;
  return Status::kOk;
}

}  // namespace sigmaplan
