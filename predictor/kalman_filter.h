// Constant-velocity Kalman filter for tracking one person in the plane from
// noisy position detections.
//
// State x = [px, py, vx, vy]: position [m] and velocity [m/s], world frame.
// Motion model: continuous white-noise acceleration (the "CV" / nearly
// constant velocity model) with spectral density q = accel_noise_psd
// [m²/s³] on each axis, discretised exactly over a step dt [s]:
//
//   F(dt) = [I  dt·I]      Q(dt) = q · [dt³/3·I  dt²/2·I]
//           [0     I]                  [dt²/2·I     dt·I]
//
// Measurement z = [px, py] + v, v ~ N(0, R), R a symmetric positive-definite
// 2x2 covariance [m²].
//
// Times are int64 nanoseconds on any monotonic clock. The filter has no
// global state and no randomness; bad measurements are reported with a
// KalmanStatus and never change the state.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace sigmaplan {

/// Parameters of ConstantVelocityKalmanFilter. Every field must be finite and
/// > 0; the constructor throws std::invalid_argument naming the field.
struct KalmanParams {
  double accel_noise_psd{1.0};            ///< q [m²/s³], per axis
  double measurement_variance{0.01};      ///< default R = this * I [m²]
  double initial_velocity_variance{4.0};  ///< prior velocity variance [m²/s²], per axis
  double max_dt{1.0};                     ///< [s] longest gap bridged by one prediction
};

/// Throws std::invalid_argument ("accel_noise_psd must be > 0, got -3") if a
/// field of `params` is out of range.
void ValidateKalmanParams(const KalmanParams& params);

/// Outcome of a filter call. Anything other than kOk leaves the filter (and
/// any output arguments) unchanged.
enum class KalmanStatus {
  kOk,
  kNotInitialized,        ///< Update/PredictAt before Initialize
  kNonFinite,             ///< NaN or inf in z or R (or the result overflowed)
  kNotPositiveDefinite,   ///< R (or the innovation covariance) not symmetric PD
  kTimeWentBackwards,     ///< t_ns earlier than time_ns()
  kGapTooLong,            ///< t_ns - time_ns() > max_dt: restart the track
};

/// Lower-case name of a status, e.g. "non_finite"; "unknown" otherwise.
const char* StatusName(KalmanStatus status);

/// F(dt) of the constant-velocity model (see the file comment). dt [s].
Eigen::Matrix4d ConstantVelocityTransition(double dt);

/// Q(dt) of the continuous white-noise-acceleration model (see the file
/// comment). dt [s], accel_noise_psd [m²/s³].
Eigen::Matrix4d ConstantVelocityProcessNoise(double dt, double accel_noise_psd);

class ConstantVelocityKalmanFilter {
 public:
  using Status = KalmanStatus;

  /// Throws std::invalid_argument naming the field on bad params.
  explicit ConstantVelocityKalmanFilter(const KalmanParams& params);

  /// Starts (or restarts) a track at a first detection z [m] with covariance
  /// R [m²] at time t_ns: mean [z, 0], covariance blkdiag(R, v0·I) with
  /// v0 = initial_velocity_variance. Returns kNonFinite or
  /// kNotPositiveDefinite (state unchanged) for a bad z or R, kOk otherwise.
  /// Any time is accepted, including one before time_ns().
  Status Initialize(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, std::int64_t t_ns);

  /// Predicts to t_ns (>= time_ns(), at most max_dt later) and fuses the
  /// detection z [m] with covariance R [m²]. dt = 0 is allowed (several
  /// detections at one time). Covariance update in Joseph form; the
  /// covariance is kept exactly symmetric. On any error the state is left
  /// unchanged: see KalmanStatus.
  [[nodiscard]] Status Update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                              std::int64_t t_ns);

  /// As above with R = measurement_variance * I.
  [[nodiscard]] Status Update(const Eigen::Vector2d& z, std::int64_t t_ns);

  /// The predicted mean and covariance at t_ns (>= time_ns(), at most max_dt
  /// later), without changing the filter (e.g. to publish beliefs at the
  /// control rate). Either output may be null. Outputs are untouched on error.
  [[nodiscard]] Status PredictAt(std::int64_t t_ns, Eigen::Vector4d* mean,
                                 Eigen::Matrix4d* cov) const;

  const KalmanParams& params() const { return params_; }
  /// [px, py, vx, vy] at time_ns() [m, m/s]. Zero before Initialize.
  const Eigen::Vector4d& mean() const { return mean_; }
  /// Covariance of mean() [SI]. Zero before Initialize.
  const Eigen::Matrix4d& covariance() const { return cov_; }
  /// Time of the last Initialize or successful Update [ns].
  std::int64_t time_ns() const { return time_ns_; }
  bool initialized() const { return initialized_; }
  /// Normalized innovation squared y' S⁻¹ y of the last successful Update
  /// (chi-square with 2 dof for a consistent filter); NaN if there was none
  /// since Initialize.
  double last_nis() const { return last_nis_; }

 private:
  // Checks initialisation and time; on kOk sets *dt [s].
  Status CheckTime(std::int64_t t_ns, double* dt) const;

  KalmanParams params_;
  Eigen::Vector4d mean_{Eigen::Vector4d::Zero()};
  Eigen::Matrix4d cov_{Eigen::Matrix4d::Zero()};
  std::int64_t time_ns_{0};
  bool initialized_{false};
  double last_nis_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace sigmaplan
