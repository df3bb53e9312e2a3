#include "planner/rollout_batch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "planner/counter_rng.h"
#include "planner/fast_math.h"
#include "planner/robot_model.h"

namespace sigmaplan {
namespace {

/// [m] A robot position no agent's attention reaches (shared trajectories).
constexpr double kFarAway = 1e6;

/// One value per sample of a block: 16 doubles or 32 floats. (Measured on
/// case 1: 128 bytes is faster than 64, which leaves the units idle on
/// dependency chains, and than 256, which spills more.)
constexpr int kLaneBytes = 128;
template <typename T>
struct alignas(64) Lane {
  static constexpr int N = kLaneBytes / static_cast<int>(sizeof(T));
  T v[N];
  T& operator[](int l) { return v[l]; }
  T operator[](int l) const { return v[l]; }
};

/// An integer as wide as T: "any lane" reductions over lanes vectorise as
/// bitwise ors of these (not of bools, nor as min or max of T).
template <typename T>
using MaskInt = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;

template <typename T>
Lane<T> Broadcast(T x) {
  Lane<T> out;
  for (int l = 0; l < Lane<T>::N; ++l) out[l] = x;
  return out;
}

/// Normals4 for the lanes' samples sample0 + l: out[d][l] is draw d.
template <typename T>
void NormalsLanes(const RngKey& key, Lane<T> out[4]) {
  constexpr int N = Lane<T>::N;
  std::uint32_t words[4][N];
  PhiloxLanes<N>(key, words);
  for (int l = 0; l < N; ++l) {
    double n[4];
    BoxMuller4(words[0][l], words[1][l], words[2][l], words[3][l], n);
    for (int d = 0; d < 4; ++d) out[d][l] = static_cast<T>(n[d]);
  }
}

/// v = clip(h + [attentive and d < radius] g tanh(1/d) (p - r)/d), per lane.
/// A function of its own (not inlined) with restrict pointers: inlined into
/// the caller, GCC fails to if-convert this loop.
template <typename T>
__attribute__((noinline)) void RobotFieldAndClip(
    const T* __restrict px, const T* __restrict py, const T* __restrict rx, const T* __restrict ry,
    const T* __restrict d, const T* __restrict attentive, T gain, T radius, T u_max,
    const T* __restrict hx, const T* __restrict hy, T* __restrict vx, T* __restrict vy) {
  const T floor = static_cast<T>(kDistanceFloor);
  for (int l = 0; l < Lane<T>::N; ++l) {
    const T inv = T(1) / std::max(d[l], floor);
    const T t = gain * fast::TanhNonNegative(inv) * inv;
    // A product, not a select of attentive[l]: a conditional load would
    // keep this loop from vectorising.
    const T on = attentive[l] * (d[l] < radius ? T(1) : T(0));  // 0 or 1
    const T x = hx[l] + on * (t * (px[l] - rx[l]));
    const T y = hy[l] + on * (t * (py[l] - ry[l]));
    vx[l] = fast::Clamp(x, -u_max, u_max);
    vy[l] = fast::Clamp(y, -u_max, u_max);
  }
}

/// Variance of each velocity axis at velocity (vx, vy), in T: the lanes'
/// loop and the nominal step's constant (same bits).
template <typename T>
inline T NoiseVariance(const AgentModelParams& model, T vx, T vy) {
  if (model.noise == NoiseModel::kConstant) return static_cast<T>(model.noise_constant_variance);
  // At |v| <= kSpeedFloor the argument saturates and tanh is exactly 1.
  const T speed = std::sqrt(vx * vx + vy * vy);
  return static_cast<T>(model.noise_alpha) *
         fast::TanhNonNegative(static_cast<T>(model.noise_beta) /
                               std::max(speed, static_cast<T>(kSpeedFloor)));
}

}  // namespace

template <typename T>
struct NominalLanes {
  Lane<T> ux, uy;       ///< nominal velocity u_nom
  Lane<T> vx, vy, var;  ///< clipped, and its noise variance
};

template <typename T>
struct BatchBlock {
  std::vector<Lane<T>> sx, sy;  ///< sigma points, [agent * kSigma2 + i]
  std::vector<Lane<T>> px, py;  ///< Monte Carlo particles, [agent * K + j]
  std::vector<Lane<T>> lcb;     ///< per agent
  /// ECUT, per agent: 0 while every lane follows shared_sigma_, 1 once a
  /// lane's robot came within attention range (then sx, sy hold the lanes').
  std::vector<char> diverged;
  std::vector<NominalLanes<T>> nominal;  ///< per agent, broadcast
};

BatchRolloutEvaluator::Workspace::Workspace()
    : double_(std::make_unique<BatchBlock<double>>()),
      float_(std::make_unique<BatchBlock<float>>()) {}
BatchRolloutEvaluator::Workspace::~Workspace() = default;
BatchRolloutEvaluator::Workspace::Workspace(Workspace&&) noexcept = default;
BatchRolloutEvaluator::Workspace& BatchRolloutEvaluator::Workspace::operator=(
    Workspace&&) noexcept = default;

template <>
BatchBlock<double>& BatchRolloutEvaluator::Workspace::block<double>() {
  return *double_;
}
template <>
BatchBlock<float>& BatchRolloutEvaluator::Workspace::block<float>() {
  return *float_;
}

bool BatchRolloutEvaluator::Supports(const PlannerParams&, const AgentModelParams& model,
                                     std::string* why) {
  if (model.agent_repulsion) {
    if (why != nullptr) *why = "agent-agent repulsion is evaluated by the reference path only";
    return false;
  }
  return true;
}

BatchRolloutEvaluator::BatchRolloutEvaluator(const PlannerParams& params,
                                             const AgentModelParams& model,
                                             std::vector<Circle> obstacles)
    : params_(params), model_(model), obstacles_(std::move(obstacles)) {
  ValidatePlannerParams(params_);
  ValidateAgentModel(model_);
  std::string why;
  if (!Supports(params_, model_, &why)) throw std::invalid_argument("batch evaluator: " + why);
  weights_ = ComputeUtWeights(2, params_.prediction.ut);
  goal_field_ = MakeGoalField(params_.cost, obstacles_, params_.cost.goal);
  // Beyond the largest range an attentive mode needs, no point is attentive.
  double range = -std::numeric_limits<double>::infinity();
  for (const Mode& mode : model_.modes) {
    if (!mode.attentive) continue;
    double needs = std::numeric_limits<double>::infinity();
    for (const Activation& act : mode.activations) needs = std::min(needs, act.range);
    range = std::max(range, needs);
  }
  // A margin far above rounding (float: ~1e-7 relative in the lanes'
  // distances): the test is conservative, never wrong.
  const double margin = single() ? 1e-5 : 1e-9;
  attention_range2_ = range < 0.0 ? -1.0 : std::pow(range * (1.0 + margin) + margin, 2);
  const std::vector<Mode>& modes = model_.modes;
  if (modes.size() == 2 && modes[0].attentive && !modes[1].attentive &&
      modes[0].activations.size() == 1 &&
      modes[0].activations[0].kind == Activation::Kind::kSensingRadius) {
    simple_range_ = modes[0].activations[0].range;
  }
}

template <typename T>
BatchRolloutEvaluator::Nominal BatchRolloutEvaluator::NominalOf(const AgentModelParams& model,
                                                                const Eigen::Vector2d& u) {
  const T u_max = static_cast<T>(model.u_max);
  const T x = fast::Clamp(static_cast<T>(u.x()), -u_max, u_max);
  const T y = fast::Clamp(static_cast<T>(u.y()), -u_max, u_max);
  return {static_cast<T>(u.x()), static_cast<T>(u.y()), x, y, NoiseVariance(model, x, y)};
}

template <typename T>
void BatchRolloutEvaluator::SetNominalLane(int l, const Nominal& n, NominalLanes<T>* out) {
  out->ux[l] = static_cast<T>(n.ux);
  out->uy[l] = static_cast<T>(n.uy);
  out->vx[l] = static_cast<T>(n.vx);
  out->vy[l] = static_cast<T>(n.vy);
  out->var[l] = static_cast<T>(n.var);
}

void BatchRolloutEvaluator::SetInput(const RolloutInput& input) {
  input_ = input;
  params_.cost.goal = input.goal;
  if (input.path.cols() > 0) {  // RolloutEvaluator::SetGoal's
    path_double_.Set(input.path);
    path_float_.Set(input.path);
  } else {
    goal_field_ = UpdateGoalField(std::move(goal_field_), params_.cost, obstacles_, input.goal);
  }
  const PredictionConfig& pred = params_.prediction;
  initial_sigma_.clear();
  radii_.clear();
  belief_factor_.clear();
  nominal_.clear();
  PredictedAgents(input_, pred.max_predicted, &order_, &predicted_);
  for (const AgentBelief& b : input_.agents) {
    initial_sigma_.push_back(BeliefSigmaPoints(b, weights_, pred.diagonal_covariance));
    radii_.push_back(params_.cost.robot_radius + AgentRadius(params_.cost, b));
    belief_factor_.push_back(RobustCholesky2(b.cov, nullptr));
    const Eigen::Vector2d& u = pred.nominal_from_belief ? b.velocity : model_.u_nominal;
    nominal_.push_back(single() ? NominalOf<float>(model_, u) : NominalOf<double>(model_, u));
  }
  if (single()) {
    ComputeSharedTrajectory<float>();
  } else {
    ComputeSharedTrajectory<double>();
  }
  if (pred.variant == PredictionVariant::kConstVelocity) {
    // The const-velocity forecast does not depend on the robot: once per input.
    cv_sigma_.resize(params_.mppi.horizon);
    for (int k = 0; k < params_.mppi.horizon; ++k) {
      cv_sigma_[k].resize(input_.agents.size());
      for (size_t a = 0; a < input_.agents.size(); ++a) {
        const AgentMoments m = ConstVelocityMoments(input_.agents[a], k + 1, params_.mppi.dt, pred);
        cv_sigma_[k][a] =
            predicted_[a] ? SigmaPoints2(m.mean, m.cov, weights_, nullptr) : initial_sigma_[a];
      }
    }
  }
}

template <typename T>
void BatchRolloutEvaluator::ComputeSharedTrajectory() {
  const PredictionVariant variant = params_.prediction.variant;
  if (variant == PredictionVariant::kMonteCarlo || variant == PredictionVariant::kConstVelocity) {
    return;
  }
  const int agents = static_cast<int>(input_.agents.size());
  const int horizon = params_.mppi.horizon;
  const Switching switching = SwitchingOf(variant);
  // Sized in place: after the first input nothing is allocated here.
  shared_sigma_.resize(horizon + 1);
  shared_mean_.resize(horizon + 1);
  shared_repaired_.resize(horizon);
  shared_reach2_.resize(horizon + 1);
  for (int k = 0; k <= horizon; ++k) {
    shared_sigma_[k].resize(agents);
    shared_mean_[k].resize(agents);
    shared_reach2_[k].resize(agents);
    if (k < horizon) shared_repaired_[k].resize(agents);
  }
  // The robot far from every agent: no point is attentive, and the robot's
  // position enters the step only multiplied by that zero. Agents are
  // independent then: one per lane, a block's worth at a time, in the same
  // per-lane arithmetic as EvaluateBlock's.
  constexpr int N = Lane<T>::N;
  const Lane<T> far = Broadcast(static_cast<T>(kFarAway));
  BatchBlock<T>& block = shared_workspace_.block<T>();
  block.sx.resize(kSigma2);
  block.sy.resize(kSigma2);
  for (int a0 = 0; a0 < agents; a0 += N) {
    const int n = std::min(N, agents - a0);
    NominalLanes<T> nominal;  // lane l: agent a0 + l's
    for (int l = 0; l < N; ++l) SetNominalLane(l, nominal_[a0 + std::min(l, n - 1)], &nominal);
    for (int i = 0; i < kSigma2; ++i) {
      for (int l = 0; l < N; ++l) {
        const Eigen::Vector2d& p = initial_sigma_[a0 + std::min(l, n - 1)][i];
        block.sx[i][l] = static_cast<T>(p.x());
        block.sy[i][l] = static_cast<T>(p.y());
      }
    }
    for (int k = 0; k <= horizon; ++k) {
      if (k > 0) {
        char repaired[N];
        long jittered = 0;
        EcutAgentStep(&block, 0, far.v, far.v, nominal, switching, n, &jittered, repaired);
        for (int l = 0; l < n; ++l) shared_repaired_[k - 1][a0 + l] = repaired[l];
      }
      for (int l = 0; l < n; ++l) {
        for (int i = 0; i < kSigma2; ++i) {
          shared_sigma_[k][a0 + l][i] = {block.sx[i][l], block.sy[i][l]};
        }
      }
    }
  }
  // Agents not predicted stay where their beliefs are.
  for (int a = 0; a < agents; ++a) {
    if (predicted_[a]) continue;
    for (int k = 0; k <= horizon; ++k) {
      shared_sigma_[k][a] = initial_sigma_[a];
      if (k < horizon) shared_repaired_[k][a] = 0;
    }
  }
  if (switching == Switching::kMean) {  // mean-based switching tests the mean
    for (int k = 0; k <= horizon; ++k) {
      for (int a = 0; a < agents; ++a)
        shared_mean_[k][a] = SigmaMean2(shared_sigma_[k][a], weights_);
    }
  }
  // The attention test's first stage (EvaluateBlock): the disc around the
  // first point that holds them all (triangle inequality; a margin above
  // rounding), widened by the attention range.
  for (int k = 0; k <= horizon; ++k) {
    for (int a = 0; a < agents; ++a) {
      double spread2 = 0.0;
      if (switching != Switching::kMean) {
        const Sigma2& s = shared_sigma_[k][a];
        for (int i = 1; i < kSigma2; ++i) spread2 = std::max(spread2, (s[i] - s[0]).squaredNorm());
      }
      const double reach = std::sqrt(attention_range2_) + std::sqrt(spread2);
      shared_reach2_[k][a] = attention_range2_ < 0.0 ? -1.0 : reach * reach * (1.0 + 1e-9);
    }
  }
}

template <typename T>
void BatchRolloutEvaluator::AgentVelocity(const T* px, const T* py, const T* rx, const T* ry,
                                          bool robot_allowed, const NominalLanes<T>& nominal,
                                          T* __restrict vx, T* __restrict vy,
                                          T* __restrict var) const {
  constexpr int N = Lane<T>::N;
  // Parameters as locals: the compiler need not assume the outputs alias them.
  const T gain = static_cast<T>(model_.gain), radius = static_cast<T>(model_.influence_radius);
  const T u_max = static_cast<T>(model_.u_max);
  const T distance_floor = static_cast<T>(kDistanceFloor);
  const T speed_floor = static_cast<T>(kSpeedFloor);
  // Passive velocity: nominal plus the nearest obstacle's field (the heading).
  T hx[N], hy[N];
  for (int l = 0; l < N; ++l) {
    hx[l] = nominal.ux[l];
    hy[l] = nominal.uy[l];
  }
  // Squared distance to the nearest obstacle (sqrt is monotonic): the
  // minimum over obstacles, with no per-lane bookkeeping of which one.
  constexpr T kInf = std::numeric_limits<T>::infinity();
  T best2[N];
  for (int l = 0; l < N; ++l) best2[l] = kInf;
  for (const Circle& c : obstacles_) {
    const T cx = static_cast<T>(c.center.x()), cy = static_cast<T>(c.center.y());
    for (int l = 0; l < N; ++l) {
      const T dx = px[l] - cx, dy = py[l] - cy;
      best2[l] = std::min(best2[l], dx * dx + dy * dy);
    }
  }
  // No lane within the nearest obstacle's influence: the field is zero
  // there (inv = 0), so its tanh and divisions are skipped.
  // (Squared, with a margin above rounding; the lanes test exactly.)
  const T radius2 = radius * radius * T(1.0001);
  MaskInt<T> near = 0;
  for (int l = 0; l < N; ++l) near |= best2[l] < radius2 ? 1 : 0;
  T ox[N], oy[N], orad[N];  // read only where some lane is near (orad: also by the walls)
  if (near == 0) {
    for (int l = 0; l < N; ++l) orad[l] = T(0);
  } else {
    // Which obstacle: the first at that squared distance (bit for bit the
    // same), found from the last back. Blends as 0/1 products: GCC makes
    // a select of a running value a masked store, slow here.
    const Circle& last = obstacles_.back();
    for (int l = 0; l < N; ++l) {
      ox[l] = static_cast<T>(last.center.x());
      oy[l] = static_cast<T>(last.center.y());
      orad[l] = static_cast<T>(last.radius);
    }
    for (int c = static_cast<int>(obstacles_.size()) - 2; c >= 0; --c) {
      const T cx = static_cast<T>(obstacles_[c].center.x());
      const T cy = static_cast<T>(obstacles_[c].center.y());
      const T cr = static_cast<T>(obstacles_[c].radius);
      for (int l = 0; l < N; ++l) {
        const T dx = px[l] - cx, dy = py[l] - cy;
        const T is = dx * dx + dy * dy == best2[l] ? T(1) : T(0);
        ox[l] = is * cx + (T(1) - is) * ox[l];
        oy[l] = is * cy + (T(1) - is) * oy[l];
        orad[l] = is * cr + (T(1) - is) * orad[l];
      }
    }
  }
  // The walls of a map: their distance and direction in every lane (one
  // interpolation), used where some lane is within their influence.
  const DistanceField* map = params_.cost.map.get();
  T wall_distance[N], gx[N], gy[N];
  MaskInt<T> wall_near = 0;
  if (map != nullptr) {
    map->AwayLanes<T, N>(px, py, wall_distance, gx, gy);
    for (int l = 0; l < N; ++l) wall_near |= wall_distance[l] < radius ? 1 : 0;
  }
  const bool any_field = near != 0 || wall_near != 0;
  T circle_weight[N];  // 1 where the nearest circle's field applies
  for (int l = 0; l < N; ++l) circle_weight[l] = T(1);
  if (wall_near != 0) {
    // The walls where they are nearer than the nearest circle's boundary
    // and have a direction (ObstacleField's choice); the circle elsewhere.
    for (int l = 0; l < N; ++l) {
      const T best = std::sqrt(best2[l]);
      const T h = wall_distance[l];
      const T g = std::sqrt(gx[l] * gx[l] + gy[l] * gy[l]);
      const bool circle = best < radius;
      const T wall = h < radius && g > T(0) && (!circle || h < best - orad[l]) ? T(1) : T(0);
      const T tw = gain * fast::TanhNonNegative(T(1) / std::max(h, distance_floor));
      const T along = wall * tw / (g > T(0) ? g : T(1));
      hx[l] += along * gx[l];
      hy[l] += along * gy[l];
      circle_weight[l] = T(1) - wall;
    }
  }
  if (near != 0) {
    for (int l = 0; l < N; ++l) {
      const T best = std::sqrt(best2[l]);
      const T clearance = std::max(best - orad[l], distance_floor);
      const T t = circle_weight[l] * gain * fast::TanhNonNegative(T(1) / clearance);
      const T inv = best < radius ? T(1) / std::max(best, distance_floor) : T(0);
      hx[l] += t * (px[l] - ox[l]) * inv;
      hy[l] += t * (py[l] - oy[l]) * inv;
    }
  }
  // Mode: the first whose activations all hold. Masks are 0 / 1 values (not
  // bools) so that the loops stay branch-free.
  T attentive[N] = {};
  T d[N];
  for (int l = 0; l < N; ++l) {
    const T tx = rx[l] - px[l], ty = ry[l] - py[l];
    d[l] = std::sqrt(tx * tx + ty * ty);
  }
  if (robot_allowed && simple_range_ > 0.0) {
    const T range = static_cast<T>(simple_range_);
    for (int l = 0; l < N; ++l) attentive[l] = d[l] <= range ? T(1) : T(0);
  } else if (robot_allowed) {
    T undecided[N];
    for (int l = 0; l < N; ++l) undecided[l] = 1;
    for (const Mode& mode : model_.modes) {
      T holds[N];
      for (int l = 0; l < N; ++l) holds[l] = 1;
      for (const Activation& a : mode.activations) {
        const T range = static_cast<T>(a.range);
        const T cos_half = static_cast<T>(std::cos(a.half_angle));
        if (a.kind == Activation::Kind::kSensingRadius) {
          for (int l = 0; l < N; ++l) holds[l] *= d[l] - range <= T(0) ? T(1) : T(0);
        } else {
          for (int l = 0; l < N; ++l) {
            const T h = std::sqrt(hx[l] * hx[l] + hy[l] * hy[l]);
            const T dot = hx[l] * (rx[l] - px[l]) + hy[l] * (ry[l] - py[l]);
            const T sees = (h <= speed_floor ? T(1) : T(0)) +
                           (d[l] <= distance_floor ? T(1) : T(0)) +
                           (dot >= cos_half * h * d[l] ? T(1) : T(0));
            holds[l] *= (d[l] - range <= T(0) ? T(1) : T(0)) * (sees > T(0) ? T(1) : T(0));
          }
        }
      }
      const T value = mode.attentive ? T(1) : T(0);
      for (int l = 0; l < N; ++l) {
        const T take = undecided[l] * holds[l];
        attentive[l] += take * value;
        undecided[l] -= take;
      }
    }
  }
  // No lane attentive within the robot's influence: the robot's field is
  // zero (on = 0), so only the clip is left.
  MaskInt<T> on = 0;
  for (int l = 0; l < N; ++l) on |= d[l] < radius && attentive[l] != T(0) ? 1 : 0;
  const bool any_on = on != 0;
  if (!any_on && !any_field) {
    // Every lane at its nominal velocity: its clip and noise variance, the
    // same bits as computing them lane by lane.
    for (int l = 0; l < N; ++l) {
      vx[l] = nominal.vx[l];
      vy[l] = nominal.vy[l];
      var[l] = nominal.var[l];
    }
    return;
  }
  if (any_on) {
    RobotFieldAndClip(px, py, rx, ry, d, attentive, gain, radius, u_max, hx, hy, vx, vy);
  } else {
    for (int l = 0; l < N; ++l) {
      vx[l] = fast::Clamp(hx[l], -u_max, u_max);
      vy[l] = fast::Clamp(hy[l], -u_max, u_max);
    }
  }
  for (int l = 0; l < N; ++l) var[l] = NoiseVariance(model_, vx[l], vy[l]);
}

template <typename T>
void BatchRolloutEvaluator::EcutAgentStep(BatchBlock<T>* b, int a, const T* rx, const T* ry,
                                          const NominalLanes<T>& nominal, Switching switching,
                                          int count, long* jittered, char* repaired_lanes) const {
  constexpr int N = Lane<T>::N;
  const T mean0 = static_cast<T>(weights_.mean0), other = static_cast<T>(weights_.other);
  const T spread = static_cast<T>(weights_.spread);
  const T sigma_wc[kSigma2] = {static_cast<T>(weights_.cov0), other, other, other, other};
  const T dt = static_cast<T>(params_.mppi.dt);
  const T jitter = static_cast<T>(kRelativeJitter);
  const bool diagonal = params_.prediction.diagonal_covariance;
  Lane<T>* sx = &b->sx[a * kSigma2];
  Lane<T>* sy = &b->sy[a * kSigma2];
  // Plain arrays (not Lanes): GCC does not vectorise the compression loop's
  // reads of Lane members.
  alignas(64) T fx[kSigma2][N], fy[kSigma2][N], q[kSigma2][N];
  if (switching == Switching::kMean) {
    Lane<T> mx, my, vx, vy, var;
    for (int l = 0; l < N; ++l) {
      mx[l] = mean0 * sx[0][l];
      my[l] = mean0 * sy[0][l];
    }
    for (int i = 1; i < kSigma2; ++i) {
      for (int l = 0; l < N; ++l) {
        mx[l] += other * sx[i][l];
        my[l] += other * sy[i][l];
      }
    }
    AgentVelocity(mx.v, my.v, rx, ry, true, nominal, vx.v, vy.v, var.v);
    for (int i = 0; i < kSigma2; ++i) {
      for (int l = 0; l < N; ++l) {
        fx[i][l] = sx[i][l] + dt * vx[l];
        fy[i][l] = sy[i][l] + dt * vy[l];
        q[i][l] = dt * dt * var[l];
      }
    }
  } else {
    for (int i = 0; i < kSigma2; ++i) {
      Lane<T> vx, vy, var;
      AgentVelocity(sx[i].v, sy[i].v, rx, ry, switching != Switching::kNever, nominal, vx.v, vy.v,
                    var.v);
      for (int l = 0; l < N; ++l) {
        fx[i][l] = sx[i][l] + dt * vx[l];
        fy[i][l] = sy[i][l] + dt * vy[l];
        q[i][l] = dt * dt * var[l];
      }
    }
  }
  // Closed-form compression, then new sigma points (2x2 Cholesky with repair).
  // Repairs are counted after the loop: a long reduction inside it would
  // keep float lanes from vectorising.
  const T keep_cxy = diagonal ? T(0) : T(1);  // a product: no branch in the loop
  T repaired[N];
  for (int l = 0; l < N; ++l) {
    T mux = mean0 * fx[0][l], muy = mean0 * fy[0][l];
    for (int i = 1; i < kSigma2; ++i) {
      mux += other * fx[i][l];
      muy += other * fy[i][l];
    }
    T cxx = 0, cxy = 0, cyy = 0;
    for (int i = 0; i < kSigma2; ++i) {
      const T dx = fx[i][l] - mux, dy = fy[i][l] - muy;
      cxx += sigma_wc[i] * (q[i][l] + dx * dx);
      cxy += sigma_wc[i] * (dx * dy);
      cyy += sigma_wc[i] * (q[i][l] + dy * dy);
    }
    cxy *= keep_cxy;
    const T half_trace = T(0.5) * (cxx + cyy);
    const T radius = std::sqrt(T(0.25) * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    const T margin = jitter * std::max(std::max(std::abs(cxx), std::abs(cyy)), T(1e-12));
    const T min_eig = half_trace - radius;
    const bool repair = !(min_eig > margin);
    const T shift = repair ? margin - min_eig : T(0);
    repaired[l] = repair ? T(1) : T(0);
    const T l00 = std::sqrt(cxx + shift);
    const T l10 = cxy / l00;
    const T l11 = std::sqrt(std::max(cyy + shift - l10 * l10, T(0)));
    const T c0x = spread * l00, c0y = spread * l10, c1y = spread * l11;
    sx[0][l] = mux;
    sy[0][l] = muy;
    sx[1][l] = mux + c0x;
    sy[1][l] = muy + c0y;
    sx[2][l] = mux;
    sy[2][l] = muy + c1y;
    sx[3][l] = mux - c0x;
    sy[3][l] = muy - c0y;
    sx[4][l] = mux;
    sy[4][l] = muy - c1y;
  }
  for (int l = 0; l < count; ++l) *jittered += repaired[l] != T(0) ? 1 : 0;
  if (repaired_lanes != nullptr) {
    for (int l = 0; l < N; ++l) repaired_lanes[l] = repaired[l] != T(0) ? 1 : 0;
  }
}

void BatchRolloutEvaluator::Evaluate(const ControlSamples& samples, int begin, int end,
                                     double* costs, RepairStats* stats,
                                     Workspace* workspace) const {
  std::optional<Workspace> local;
  if (workspace == nullptr) workspace = &local.emplace();
  if (single()) {
    EvaluateIn(samples, begin, end, costs, stats, &workspace->block<float>());
  } else {
    EvaluateIn(samples, begin, end, costs, stats, &workspace->block<double>());
  }
}

template <typename T>
void BatchRolloutEvaluator::EvaluateIn(const ControlSamples& samples, int begin, int end,
                                       double* costs, RepairStats* stats,
                                       BatchBlock<T>* block) const {
  const size_t agents = input_.agents.size();
  block->sx.resize(agents * kSigma2);
  block->sy.resize(agents * kSigma2);
  block->lcb.resize(agents);
  block->diverged.resize(agents);
  block->nominal.resize(agents);
  for (size_t a = 0; a < agents; ++a) {  // agent a's nominal velocity in every lane
    for (int l = 0; l < Lane<T>::N; ++l) SetNominalLane(l, nominal_[a], &block->nominal[a]);
  }
  if (params_.prediction.variant == PredictionVariant::kMonteCarlo) {
    block->px.resize(agents * params_.prediction.mc_particles);
    block->py.resize(agents * params_.prediction.mc_particles);
  }
  constexpr int N = Lane<T>::N;
  for (int m0 = begin; m0 < end; m0 += N) {
    EvaluateBlock(samples, m0, std::min(N, end - m0), block, costs, stats);
  }
}

template <typename T>
void BatchRolloutEvaluator::EvaluateBlock(const ControlSamples& samples, int m0, int count,
                                          BatchBlock<T>* b, double* costs,
                                          RepairStats* stats) const {
  constexpr int N = Lane<T>::N;
  using LaneT = Lane<T>;
  const PredictionConfig& pred = params_.prediction;
  const CostParams& cost = params_.cost;
  const T dt = static_cast<T>(params_.mppi.dt);
  const int horizon = params_.mppi.horizon;
  const int agents = static_cast<int>(input_.agents.size());
  const T sigma_w[kSigma2] = {static_cast<T>(weights_.mean0), static_cast<T>(weights_.other),
                              static_cast<T>(weights_.other), static_cast<T>(weights_.other),
                              static_cast<T>(weights_.other)};
  const int particles = pred.mc_particles;
  const bool monte_carlo = pred.variant == PredictionVariant::kMonteCarlo;
  const bool ecut = !monte_carlo && pred.variant != PredictionVariant::kConstVelocity;
  const Switching switching = SwitchingOf(pred.variant);
  const auto sample0 = static_cast<std::uint32_t>(m0);
  const int ipa = ParticleIndicesPerAgent(particles);
  // Cost parameters in T.
  const T risk_alpha = static_cast<T>(cost.risk_alpha);
  const T barrier_floor = static_cast<T>(cost.barrier_floor);
  const T inv_range = static_cast<T>(1.0 / cost.barrier_range);
  auto barrier = [&](T w, T d) {  // SafetyCost's
    const T floored = std::max(d, barrier_floor);
    const T t = std::max(T(1) - floored * inv_range, T(0));
    return w * t * t / floored;
  };
  const T goal_weight = static_cast<T>(cost.goal_weight);
  const T goal_x = static_cast<T>(cost.goal.x()), goal_y = static_cast<T>(cost.goal.y());
  const GoalField* field = goal_field_.get();
  const bool linear = cost.linear_goal;
  const PolylineDistance<T>* path = nullptr;
  if (input_.path.cols() > 0) {
    if constexpr (std::is_same_v<T, float>) {
      path = &path_float_;
    } else {
      path = &path_double_;
    }
  }
  const T path_weight = static_cast<T>(params_.path_following.weight);
  // GoalAndPathCost's, for every lane of a block.
  auto goal_costs = [&](const LaneT& x, const LaneT& y, LaneT* out) {
    if (path != nullptr) {
      LaneT off, to_go;
      path->NearestLanes(x.v, y.v, N, off.v, to_go.v);
      for (int l = 0; l < N; ++l) {
        const T d = off[l] + to_go[l];
        (*out)[l] = goal_weight * (linear ? d : d * d) + path_weight * off[l];
      }
      return;
    }
    if (field != nullptr) {
      LaneT d;
      field->LookupLanes<T, N>(x.v, y.v, d.v);
      for (int l = 0; l < N; ++l) (*out)[l] = goal_weight * (linear ? d[l] : d[l] * d[l]);
      return;
    }
    for (int l = 0; l < N; ++l) {
      const T gx = x[l] - goal_x, gy = y[l] - goal_y;
      const T d2 = gx * gx + gy * gy;
      (*out)[l] = goal_weight * (linear ? std::sqrt(d2) : d2);
    }
  };
  long jittered = 0;

  // Initial agent state: ECUT agents start on the shared trajectory.
  std::fill(b->diverged.begin(), b->diverged.end(), 0);
  if (monte_carlo) {
    for (int a = 0; a < agents; ++a) {
      const T mu_x = static_cast<T>(input_.agents[a].mean.x());
      const T mu_y = static_cast<T>(input_.agents[a].mean.y());
      const Eigen::Matrix<T, 2, 2> f = belief_factor_[a].cast<T>();
      for (int j = 0; j < particles; j += 2) {
        LaneT n[4];
        NormalsLanes({input_.seed, input_.iteration, sample0, 0, RngPurpose::kParticleInit,
                      static_cast<std::uint32_t>(a * ipa + j / 2)},
                     n);
        for (int q = 0; q < 2 && j + q < particles; ++q) {
          LaneT& x = b->px[a * particles + j + q];
          LaneT& y = b->py[a * particles + j + q];
          for (int l = 0; l < N; ++l) {
            x[l] = mu_x + (f(0, 0) * n[2 * q][l] + f(0, 1) * n[2 * q + 1][l]);
            y[l] = mu_y + (f(1, 0) * n[2 * q][l] + f(1, 1) * n[2 * q + 1][l]);
          }
        }
      }
    }
  }

  LaneT rx = Broadcast(static_cast<T>(input_.robot.x()));
  LaneT ry = Broadcast(static_cast<T>(input_.robot.y()));
  LaneT rt = Broadcast(static_cast<T>(input_.robot.z()));
  LaneT total = Broadcast(T(0));
  LaneT obstruct;  // Obstruction summed over the agents, each step
  const T obstruction_weight = static_cast<T>(cost.obstruction_weight * input_.obstruction_scale);
  const T obstruction_range = static_cast<T>(model_.influence_radius);
  const double inv_noise = 1.0 / params_.mppi.noise_variance;
  for (int k = 0; k < horizon; ++k) {
    // Controls of the lanes (padding lanes repeat the last sample).
    LaneT ux, uy;
    for (int l = 0; l < N; ++l) {
      const int m = m0 + std::min(l, count - 1);
      ux[l] = static_cast<T>(samples.ux(m, k));
      uy[l] = static_cast<T>(samples.uy(m, k));
    }
    // Agents step with the robot where it is now.
    if (ecut) {
      for (int a = 0; a < agents; ++a) {
        if (!predicted_[a]) continue;  // on its (static) shared trajectory
        if (!b->diverged[a]) {
          // Every lane's agent is on the shared trajectory (robot far away)
          // until a lane's robot comes within attention range of a point
          // whose mode decides the step: then the block goes its own way.
          bool near = false;
          if (switching != Switching::kNever && attention_range2_ >= 0.0) {
            const Sigma2& shared = shared_sigma_[k][a];
            const int points = switching == Switching::kMean ? 1 : kSigma2;
            auto point = [&](int i) -> const Eigen::Vector2d& {
              return switching == Switching::kMean ? shared_mean_[k][a] : shared[i];
            };
            // Any lane within range of a point: first within the disc that
            // holds them all (shared_reach2_), then exactly.
            std::int64_t any = 0;
            auto within = [&](const Eigen::Vector2d& p, double range2) {
              const double x = p.x(), y = p.y();
              for (int l = 0; l < N; ++l) {
                const double tx = rx[l] - x, ty = ry[l] - y;
                any |= tx * tx + ty * ty <= range2 ? 1 : 0;
              }
            };
            within(point(0), shared_reach2_[k][a]);
            if (any != 0 && points > 1) {
              any = 0;
              for (int i = 0; i < points; ++i) within(point(i), attention_range2_);
            }
            near = any != 0;
          }
          if (!near) {
            jittered += shared_repaired_[k][a] ? count : 0;
            continue;
          }
          b->diverged[a] = 1;
          for (int i = 0; i < kSigma2; ++i) {
            b->sx[a * kSigma2 + i] = Broadcast(static_cast<T>(shared_sigma_[k][a][i].x()));
            b->sy[a * kSigma2 + i] = Broadcast(static_cast<T>(shared_sigma_[k][a][i].y()));
          }
        }
        EcutAgentStep(b, a, rx.v, ry.v, b->nominal[a], switching, count, &jittered);
      }
    } else if (monte_carlo) {
      for (int a = 0; a < agents; ++a) {
        if (!predicted_[a]) continue;  // its particles stay where they were drawn
        for (int j = 0; j < particles; j += 2) {
          LaneT n[4];
          NormalsLanes({input_.seed, input_.iteration, sample0, static_cast<std::uint32_t>(k + 1),
                        RngPurpose::kParticleStep, static_cast<std::uint32_t>(a * ipa + j / 2)},
                       n);
          for (int q = 0; q < 2 && j + q < particles; ++q) {
            LaneT& x = b->px[a * particles + j + q];
            LaneT& y = b->py[a * particles + j + q];
            LaneT vx, vy, var;
            AgentVelocity(x.v, y.v, rx.v, ry.v, true, b->nominal[a], vx.v, vy.v, var.v);
            for (int l = 0; l < N; ++l) {
              const T sd = std::sqrt(var[l]);
              x[l] += dt * (vx[l] + sd * n[2 * q][l]);
              y[l] += dt * (vy[l] + sd * n[2 * q + 1][l]);
            }
          }
        }
      }
    }
    // Robot step.
    if (params_.robot.kind == RobotKind::kSingleIntegrator) {
      for (int l = 0; l < N; ++l) {
        rx[l] += dt * ux[l];
        ry[l] += dt * uy[l];
      }
    } else if constexpr (std::is_same_v<T, float>) {
      // RobotStep in float with a polynomial sine and cosine: the loop
      // vectorises (std::sincos is a call per lane).
      for (int l = 0; l < N; ++l) {
        float sin_t, cos_t;
        fast::SinCos(rt[l], &sin_t, &cos_t);
        rx[l] += dt * ux[l] * cos_t;
        ry[l] += dt * ux[l] * sin_t;
        rt[l] += dt * uy[l];
      }
    } else {
      for (int l = 0; l < N; ++l) {
        const Eigen::Vector3d x =
            RobotStep(RobotKind::kUnicycle, {rx[l], ry[l], rt[l]}, {ux[l], uy[l]}, params_.mppi.dt);
        rx[l] = static_cast<T>(x.x());
        ry[l] = static_cast<T>(x.y());
        rt[l] = static_cast<T>(x.z());
      }
    }
    // Stage cost at the new state.
    obstruct = Broadcast(T(0));
    for (int a = 0; a < agents; ++a) {
      T px[kSigma2][N], py[kSigma2][N];  // ECUT and const-velocity: the agent's points
      LaneT& lcb = b->lcb[a];
      const T radii = static_cast<T>(radii_[a]);  // DistanceLcb's robot_radius + agent radius
      if (monte_carlo) {
        const T wk = T(1) / static_cast<T>(particles);
        LaneT mu = Broadcast(T(0)), var = Broadcast(T(0));
        for (int j = 0; j < particles; ++j) {
          const LaneT& x = b->px[a * particles + j];
          const LaneT& y = b->py[a * particles + j];
          for (int l = 0; l < N; ++l) {
            const T dx = rx[l] - x[l], dy = ry[l] - y[l];
            mu[l] += wk * (std::sqrt(dx * dx + dy * dy) - radii);
          }
        }
        for (int j = 0; j < particles; ++j) {
          const LaneT& x = b->px[a * particles + j];
          const LaneT& y = b->py[a * particles + j];
          for (int l = 0; l < N; ++l) {
            const T dx = rx[l] - x[l], dy = ry[l] - y[l];
            const T e = (std::sqrt(dx * dx + dy * dy) - radii) - mu[l];
            var[l] += wk * e * e;
          }
        }
        for (int l = 0; l < N; ++l) {
          lcb[l] = mu[l] - risk_alpha * std::sqrt(std::max(var[l], T(0)));
        }
      } else {
        // The lanes' own points, or the points all lanes share (broadcast).
        if (ecut && b->diverged[a]) {
          for (int i = 0; i < kSigma2; ++i) {
            for (int l = 0; l < N; ++l) {
              px[i][l] = b->sx[a * kSigma2 + i][l];
              py[i][l] = b->sy[a * kSigma2 + i][l];
            }
          }
        } else {
          const Sigma2& p = ecut ? shared_sigma_[k + 1][a] : cv_sigma_[k][a];
          for (int i = 0; i < kSigma2; ++i) {
            const T x = static_cast<T>(p[i].x()), y = static_cast<T>(p[i].y());
            for (int l = 0; l < N; ++l) {
              px[i][l] = x;
              py[i][l] = y;
            }
          }
        }
        for (int l = 0; l < N; ++l) {
          T d[kSigma2];
          T mu = 0;
          for (int i = 0; i < kSigma2; ++i) {
            const T dx = rx[l] - px[i][l], dy = ry[l] - py[i][l];
            d[i] = std::sqrt(dx * dx + dy * dy) - radii;
            mu += sigma_w[i] * d[i];
          }
          T var = 0;
          for (int i = 0; i < kSigma2; ++i) var += sigma_w[i] * (d[i] - mu) * (d[i] - mu);
          lcb[l] = mu - risk_alpha * std::sqrt(std::max(var, T(0)));
        }
      }
      if (obstruction_weight > T(0)) {
        // The agent's predicted mean in every lane: its points' or particles'.
        LaneT mx = Broadcast(T(0)), my = Broadcast(T(0));
        if (monte_carlo) {
          const T wk = T(1) / static_cast<T>(particles);
          for (int j = 0; j < particles; ++j) {
            for (int l = 0; l < N; ++l) {
              mx[l] += wk * b->px[a * particles + j][l];
              my[l] += wk * b->py[a * particles + j][l];
            }
          }
        } else {
          for (int i = 0; i < kSigma2; ++i) {
            for (int l = 0; l < N; ++l) {
              mx[l] += sigma_w[i] * px[i][l];
              my[l] += sigma_w[i] * py[i][l];
            }
          }
        }
        const NominalLanes<T>& u = b->nominal[a];
        for (int l = 0; l < N; ++l) {
          obstruct[l] +=
              Obstruction(rx[l] - mx[l], ry[l] - my[l], u.ux[l], u.uy[l], obstruction_range);
        }
      }
    }
    LaneT qh = Broadcast(T(0));
    if (agents > 0) {
      if (cost.risk_form == RiskForm::kMin) {
        const T weight = static_cast<T>(AgentWeightAt(cost, k));
        LaneT lo = b->lcb[0];  // the minimum over agents, lanes innermost
        for (int a = 1; a < agents; ++a) {
          for (int l = 0; l < N; ++l) lo[l] = std::min(lo[l], b->lcb[a][l]);
        }
        for (int l = 0; l < N; ++l) qh[l] = barrier(weight, lo[l]);
      } else {
        const T wa = static_cast<T>(AgentWeightAt(cost, k) / agents);
        for (int a = 0; a < agents; ++a) {
          for (int l = 0; l < N; ++l) qh[l] += barrier(wa, b->lcb[a][l]);
        }
      }
    }
    if (obstruction_weight > T(0)) {
      const T w = static_cast<T>(input_.obstruction_scale * ObstructionWeightAt(cost, k));
      for (int l = 0; l < N; ++l) qh[l] += w * obstruct[l];
    }
    if (!obstacles_.empty() || cost.map) {
      LaneT clear = Broadcast(std::numeric_limits<T>::infinity());
      const T robot_radius = static_cast<T>(cost.robot_radius);
      if (cost.map) {
        cost.map->LookupLanes<T, N>(rx.v, ry.v, clear.v);
        for (int l = 0; l < N; ++l) clear[l] -= robot_radius;
      }
      for (const Circle& c : obstacles_) {
        const T sub = cost.obstacle_center_distance ? T(0) : static_cast<T>(c.radius);
        const T cx = static_cast<T>(c.center.x()), cy = static_cast<T>(c.center.y());
        for (int l = 0; l < N; ++l) {
          const T dx = rx[l] - cx, dy = ry[l] - cy;
          clear[l] = std::min(clear[l], (std::sqrt(dx * dx + dy * dy) - sub) - robot_radius);
        }
      }
      const T weight = static_cast<T>(cost.obstacle_weight);
      for (int l = 0; l < N; ++l) qh[l] += barrier(weight, clear[l]);
    }
    const T vkx = static_cast<T>(input_.nominal(0, k) * inv_noise * cost.control_weight);
    const T vky = static_cast<T>(input_.nominal(1, k) * inv_noise * cost.control_weight);
    LaneT goal;
    goal_costs(rx, ry, &goal);
    for (int l = 0; l < N; ++l) {
      const T qu = vkx * ux[l] + vky * uy[l];
      total[l] += goal[l] + qh[l] + qu;
    }
  }
  LaneT goal;
  goal_costs(rx, ry, &goal);
  for (int l = 0; l < count; ++l) costs[m0 + l] = static_cast<double>(total[l] + goal[l]);
  if (stats != nullptr) stats->jittered += jittered;
}

}  // namespace sigmaplan
