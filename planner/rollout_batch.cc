#include "planner/rollout_batch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "planner/counter_rng.h"
#include "planner/fast_math.h"
#include "planner/robot_model.h"

namespace sigmaplan {
namespace {

constexpr int L = BatchRolloutEvaluator::kLanes;

/// [m] A robot position no agent's attention reaches (shared trajectories).
constexpr double kFarAway = 1e6;

struct alignas(64) Lane {
  double v[L];
  double& operator[](int l) { return v[l]; }
  double operator[](int l) const { return v[l]; }
};

Lane Broadcast(double x) {
  Lane out;
  for (int l = 0; l < L; ++l) out[l] = x;
  return out;
}

/// Normals4 for the lanes' samples sample0 + l: out[d][l] is draw d.
void NormalsLanes(const RngKey& key, Lane out[4]) {
  std::uint32_t c0[L], c1[L], c2[L], c3[L];
  for (int l = 0; l < L; ++l) {
    c0[l] = key.iteration;
    c1[l] = key.sample + static_cast<std::uint32_t>(l);
    c2[l] = key.step;
    c3[l] = CounterWord3(key.purpose, key.index);
  }
  std::array<std::uint32_t, 2> k = KeyWords(key.seed);
  for (int round = 0; round < 10; ++round) {
    for (int l = 0; l < L; ++l) {
      const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * c0[l];
      const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * c2[l];
      const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1[l] ^ k[0];
      const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3[l] ^ k[1];
      c1[l] = static_cast<std::uint32_t>(p1);
      c3[l] = static_cast<std::uint32_t>(p0);
      c0[l] = n0;
      c2[l] = n2;
    }
    k[0] += kPhiloxW0;
    k[1] += kPhiloxW1;
  }
  for (int l = 0; l < L; ++l) {
    double n[4];
    BoxMuller4(c0[l], c1[l], c2[l], c3[l], n);
    for (int d = 0; d < 4; ++d) out[d][l] = n[d];
  }
}

/// v = clip(h + [attentive and d < radius] g tanh(1/d) (p - r)/d), per lane.
/// A function of its own with restrict pointers: inlined into the caller, GCC
/// failed to if-convert this loop.
inline void RobotFieldAndClip(const double* __restrict px, const double* __restrict py,
                              const double* __restrict rx, const double* __restrict ry,
                              const double* __restrict d, const double* __restrict attentive,
                              double gain, double radius, double u_max, const double* __restrict hx,
                              const double* __restrict hy, double* __restrict vx,
                              double* __restrict vy) {
  for (int l = 0; l < L; ++l) {
    const double floor_d = std::max(d[l], kDistanceFloor);
    const double t = gain * fast::TanhNonNegative(1.0 / floor_d);
    const double on = d[l] < radius ? attentive[l] : 0.0;  // 0 or 1
    const double x = hx[l] + on * (t * (px[l] - rx[l]) / floor_d);
    const double y = hy[l] + on * (t * (py[l] - ry[l]) / floor_d);
    vx[l] = fast::Clamp(x, -u_max, u_max);
    vy[l] = fast::Clamp(y, -u_max, u_max);
  }
}

}  // namespace

struct BatchRolloutEvaluator::Block {
  std::vector<Lane> sx, sy;  ///< sigma points, [agent * kSigma2 + i]
  std::vector<Lane> px, py;  ///< Monte Carlo particles, [agent * K + j]
  std::vector<Lane> lcb;     ///< per agent
  /// ECUT, per agent: 0 while every lane follows shared_sigma_, 1 once a
  /// lane's robot came within attention range (then sx, sy hold the lanes').
  std::vector<char> diverged;
};

BatchRolloutEvaluator::Workspace::Workspace() : block_(std::make_unique<Block>()) {}
BatchRolloutEvaluator::Workspace::~Workspace() = default;
BatchRolloutEvaluator::Workspace::Workspace(Workspace&&) noexcept = default;
BatchRolloutEvaluator::Workspace& BatchRolloutEvaluator::Workspace::operator=(
    Workspace&&) noexcept = default;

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
  // Beyond the largest range an attentive mode needs, no point is attentive.
  double range = -std::numeric_limits<double>::infinity();
  for (const Mode& mode : model_.modes) {
    if (!mode.attentive) continue;
    double needs = std::numeric_limits<double>::infinity();
    for (const Activation& act : mode.activations) needs = std::min(needs, act.range);
    range = std::max(range, needs);
  }
  // A margin far above rounding: the test is conservative, never wrong.
  attention_range2_ = range < 0.0 ? -1.0 : std::pow(range * (1.0 + 1e-9) + 1e-9, 2);
}

void BatchRolloutEvaluator::SetInput(const RolloutInput& input) {
  input_ = input;
  params_.cost.goal = input.goal;
  const PredictionConfig& pred = params_.prediction;
  initial_sigma_.clear();
  belief_factor_.clear();
  for (const AgentBelief& b : input_.agents) {
    initial_sigma_.push_back(BeliefSigmaPoints(b, weights_, pred.diagonal_covariance));
    belief_factor_.push_back(RobustCholesky2(b.cov, nullptr));
  }
  ComputeSharedTrajectory();
  if (pred.variant == PredictionVariant::kConstVelocity) {
    // The const-velocity forecast does not depend on the robot: once per input.
    cv_sigma_.resize(params_.mppi.horizon);
    for (int k = 0; k < params_.mppi.horizon; ++k) {
      cv_sigma_[k].resize(input_.agents.size());
      for (size_t a = 0; a < input_.agents.size(); ++a) {
        const AgentMoments m = ConstVelocityMoments(input_.agents[a], k + 1, params_.mppi.dt, pred);
        cv_sigma_[k][a] = SigmaPoints2(m.mean, m.cov, weights_, nullptr);
      }
    }
  }
}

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
  for (int k = 0; k <= horizon; ++k) {
    shared_sigma_[k].resize(agents);
    shared_mean_[k].resize(agents);
    if (k < horizon) shared_repaired_[k].resize(agents);
  }
  // The robot far from every agent: no point is attentive, and the robot's
  // position enters the step only multiplied by that zero.
  const Lane far = Broadcast(kFarAway);
  Block& block = *shared_workspace_.block_;
  block.sx.resize(static_cast<size_t>(agents) * kSigma2);
  block.sy.resize(static_cast<size_t>(agents) * kSigma2);
  for (int a = 0; a < agents; ++a) {
    shared_sigma_[0][a] = initial_sigma_[a];
    for (int i = 0; i < kSigma2; ++i) {
      block.sx[a * kSigma2 + i] = Broadcast(initial_sigma_[a][i].x());
      block.sy[a * kSigma2 + i] = Broadcast(initial_sigma_[a][i].y());
    }
  }
  for (int k = 0; k < horizon; ++k) {
    for (int a = 0; a < agents; ++a) {
      long jittered = 0;
      EcutAgentStep(&block, a, far.v, far.v, switching, 1, &jittered);
      shared_repaired_[k][a] = jittered > 0 ? 1 : 0;
      for (int i = 0; i < kSigma2; ++i) {
        shared_sigma_[k + 1][a][i] = {block.sx[a * kSigma2 + i][0], block.sy[a * kSigma2 + i][0]};
      }
    }
  }
  if (switching == Switching::kMean) {  // mean-based switching tests the mean
    for (int k = 0; k <= horizon; ++k) {
      for (int a = 0; a < agents; ++a) shared_mean_[k][a] = SigmaMean2(shared_sigma_[k][a], weights_);
    }
  }
}

void BatchRolloutEvaluator::AgentVelocity(const double* px, const double* py, const double* rx,
                                          const double* ry, bool robot_allowed,
                                          double* __restrict vx, double* __restrict vy,
                                          double* __restrict var) const {
  // Parameters as locals: the compiler need not assume the outputs alias them.
  const double gain = model_.gain, radius = model_.influence_radius, u_max = model_.u_max;
  const double nominal_x = model_.u_nominal.x(), nominal_y = model_.u_nominal.y();
  // Passive velocity: nominal plus the nearest obstacle's field (the heading).
  double hx[L], hy[L];
  for (int l = 0; l < L; ++l) {
    hx[l] = nominal_x;
    hy[l] = nominal_y;
  }
  if (!obstacles_.empty()) {
    double best[L], ox[L] = {}, oy[L] = {}, orad[L] = {};
    for (int l = 0; l < L; ++l) best[l] = std::numeric_limits<double>::infinity();
    for (const Circle& c : obstacles_) {
      const double cx = c.center.x(), cy = c.center.y(), cr = c.radius;
      for (int l = 0; l < L; ++l) {
        const double dx = px[l] - cx, dy = py[l] - cy;
        const double dc = std::sqrt(dx * dx + dy * dy);
        const bool nearer = dc < best[l];
        best[l] = nearer ? dc : best[l];
        ox[l] = nearer ? cx : ox[l];
        oy[l] = nearer ? cy : oy[l];
        orad[l] = nearer ? cr : orad[l];
      }
    }
    // No lane within the nearest obstacle's influence: the field is zero
    // there (inv = 0), so its tanh and divisions are skipped.
    bool any_near = false;
    for (int l = 0; l < L; ++l) any_near |= best[l] < radius;
    if (any_near) {
      for (int l = 0; l < L; ++l) {
        const double clearance = std::max(best[l] - orad[l], kDistanceFloor);
        const double t = gain * fast::TanhNonNegative(1.0 / clearance);
        const double inv = best[l] < radius ? 1.0 / std::max(best[l], kDistanceFloor) : 0.0;
        hx[l] += t * (px[l] - ox[l]) * inv;
        hy[l] += t * (py[l] - oy[l]) * inv;
      }
    }
  }
  // Mode: the first whose activations all hold. Masks are 0.0 / 1.0 doubles
  // (not bools) so that the loops stay branch-free.
  double attentive[L] = {};
  double d[L];
  for (int l = 0; l < L; ++l) {
    const double tx = rx[l] - px[l], ty = ry[l] - py[l];
    d[l] = std::sqrt(tx * tx + ty * ty);
  }
  if (robot_allowed) {
    double undecided[L];
    for (int l = 0; l < L; ++l) undecided[l] = 1.0;
    for (const Mode& mode : model_.modes) {
      double holds[L];
      for (int l = 0; l < L; ++l) holds[l] = 1.0;
      for (const Activation& a : mode.activations) {
        const double range = a.range, cos_half = std::cos(a.half_angle);
        if (a.kind == Activation::Kind::kSensingRadius) {
          for (int l = 0; l < L; ++l) holds[l] *= d[l] - range <= 0.0 ? 1.0 : 0.0;
        } else {
          for (int l = 0; l < L; ++l) {
            const double h = std::sqrt(hx[l] * hx[l] + hy[l] * hy[l]);
            const double dot = hx[l] * (rx[l] - px[l]) + hy[l] * (ry[l] - py[l]);
            const double sees = (h <= kSpeedFloor ? 1.0 : 0.0) +
                                (d[l] <= kDistanceFloor ? 1.0 : 0.0) +
                                (dot >= cos_half * h * d[l] ? 1.0 : 0.0);
            holds[l] *= (d[l] - range <= 0.0 ? 1.0 : 0.0) * (sees > 0.0 ? 1.0 : 0.0);
          }
        }
      }
      const double value = mode.attentive ? 1.0 : 0.0;
      for (int l = 0; l < L; ++l) {
        const double take = undecided[l] * holds[l];
        attentive[l] += take * value;
        undecided[l] -= take;
      }
    }
  }
  // No lane attentive within the robot's influence: the robot's field is
  // zero (on = 0), so only the clip is left.
  bool any_on = false;
  for (int l = 0; l < L; ++l) any_on |= d[l] < radius && attentive[l] != 0.0;
  if (any_on) {
    RobotFieldAndClip(px, py, rx, ry, d, attentive, gain, radius, u_max, hx, hy, vx, vy);
  } else {
    for (int l = 0; l < L; ++l) {
      vx[l] = fast::Clamp(hx[l], -u_max, u_max);
      vy[l] = fast::Clamp(hy[l], -u_max, u_max);
    }
  }
  if (model_.noise == NoiseModel::kConstant) {
    const double constant = model_.noise_constant_variance;
    for (int l = 0; l < L; ++l) var[l] = constant;
  } else {
    // At |v| <= kSpeedFloor the argument saturates and tanh is exactly 1.
    const double alpha = model_.noise_alpha, beta = model_.noise_beta;
    for (int l = 0; l < L; ++l) {
      const double speed = std::sqrt(vx[l] * vx[l] + vy[l] * vy[l]);
      var[l] = alpha * fast::TanhNonNegative(beta / std::max(speed, kSpeedFloor));
    }
  }
}

void BatchRolloutEvaluator::EcutAgentStep(Block* b, int a, const double* rx, const double* ry,
                                          Switching switching, int count, long* jittered) const {
  const UtWeights& w = weights_;
  const double sigma_wc[kSigma2] = {w.cov0, w.other, w.other, w.other, w.other};
  const double dt = params_.mppi.dt;
  const bool diagonal = params_.prediction.diagonal_covariance;
  Lane* sx = &b->sx[a * kSigma2];
  Lane* sy = &b->sy[a * kSigma2];
  Lane fx[kSigma2], fy[kSigma2], q[kSigma2];
  if (switching == Switching::kMean) {
    Lane mx, my, vx, vy, var;
    for (int l = 0; l < L; ++l) {
      mx[l] = w.mean0 * sx[0][l];
      my[l] = w.mean0 * sy[0][l];
    }
    for (int i = 1; i < kSigma2; ++i) {
      for (int l = 0; l < L; ++l) {
        mx[l] += w.other * sx[i][l];
        my[l] += w.other * sy[i][l];
      }
    }
    AgentVelocity(mx.v, my.v, rx, ry, true, vx.v, vy.v, var.v);
    for (int i = 0; i < kSigma2; ++i) {
      for (int l = 0; l < L; ++l) {
        fx[i][l] = sx[i][l] + dt * vx[l];
        fy[i][l] = sy[i][l] + dt * vy[l];
        q[i][l] = dt * dt * var[l];
      }
    }
  } else {
    for (int i = 0; i < kSigma2; ++i) {
      Lane vx, vy, var;
      AgentVelocity(sx[i].v, sy[i].v, rx, ry, switching != Switching::kNever, vx.v, vy.v, var.v);
      for (int l = 0; l < L; ++l) {
        fx[i][l] = sx[i][l] + dt * vx[l];
        fy[i][l] = sy[i][l] + dt * vy[l];
        q[i][l] = dt * dt * var[l];
      }
    }
  }
  // Closed-form compression, then new sigma points (2x2 Cholesky with repair).
  for (int l = 0; l < L; ++l) {
    double mux = w.mean0 * fx[0][l], muy = w.mean0 * fy[0][l];
    for (int i = 1; i < kSigma2; ++i) {
      mux += w.other * fx[i][l];
      muy += w.other * fy[i][l];
    }
    double cxx = 0.0, cxy = 0.0, cyy = 0.0;
    for (int i = 0; i < kSigma2; ++i) {
      const double dx = fx[i][l] - mux, dy = fy[i][l] - muy;
      cxx += sigma_wc[i] * (q[i][l] + dx * dx);
      cxy += sigma_wc[i] * (dx * dy);
      cyy += sigma_wc[i] * (q[i][l] + dy * dy);
    }
    if (diagonal) cxy = 0.0;
    const double half_trace = 0.5 * (cxx + cyy);
    const double radius = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    const double margin = kRelativeJitter * std::max(std::max(std::abs(cxx), std::abs(cyy)), 1e-12);
    const double min_eig = half_trace - radius;
    const bool repair = !(min_eig > margin);
    const double shift = repair ? margin - min_eig : 0.0;
    *jittered += static_cast<int>(repair) & static_cast<int>(l < count);
    const double l00 = std::sqrt(cxx + shift);
    const double l10 = cxy / l00;
    const double l11 = std::sqrt(std::max(cyy + shift - l10 * l10, 0.0));
    const double c0x = w.spread * l00, c0y = w.spread * l10, c1y = w.spread * l11;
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
}

void BatchRolloutEvaluator::Evaluate(const ControlSamples& samples, int begin, int end,
                                     double* costs, RepairStats* stats,
                                     Workspace* workspace) const {
  std::optional<Workspace> local;
  if (workspace == nullptr) workspace = &local.emplace();
  Block& block = *workspace->block_;
  const size_t agents = input_.agents.size();
  block.sx.resize(agents * kSigma2);
  block.sy.resize(agents * kSigma2);
  block.lcb.resize(agents);
  block.diverged.resize(agents);
  if (params_.prediction.variant == PredictionVariant::kMonteCarlo) {
    block.px.resize(agents * params_.prediction.mc_particles);
    block.py.resize(agents * params_.prediction.mc_particles);
  }
  for (int m0 = begin; m0 < end; m0 += L) {
    EvaluateBlock(samples, m0, std::min(L, end - m0), &block, costs, stats);
  }
}

void BatchRolloutEvaluator::EvaluateBlock(const ControlSamples& samples, int m0, int count,
                                          Block* b, double* costs, RepairStats* stats) const {
  const PredictionConfig& pred = params_.prediction;
  const CostParams& cost = params_.cost;
  const double dt = params_.mppi.dt;
  const int horizon = params_.mppi.horizon;
  const int agents = static_cast<int>(input_.agents.size());
  const UtWeights& w = weights_;
  const double sigma_w[kSigma2] = {w.mean0, w.other, w.other, w.other, w.other};
  const int particles = pred.mc_particles;
  const bool monte_carlo = pred.variant == PredictionVariant::kMonteCarlo;
  const bool ecut = !monte_carlo && pred.variant != PredictionVariant::kConstVelocity;
  const Switching switching = SwitchingOf(pred.variant);
  const auto sample0 = static_cast<std::uint32_t>(m0);
  const int ipa = ParticleIndicesPerAgent(particles);
  long jittered = 0;

  // Initial agent state: ECUT agents start on the shared trajectory.
  std::fill(b->diverged.begin(), b->diverged.end(), 0);
  if (monte_carlo) {
    for (int a = 0; a < agents; ++a) {
      const Eigen::Vector2d& mu = input_.agents[a].mean;
      const Eigen::Matrix2d& f = belief_factor_[a];
      for (int j = 0; j < particles; j += 2) {
        Lane n[4];
        NormalsLanes({input_.seed, input_.iteration, sample0, 0, RngPurpose::kParticleInit,
                      static_cast<std::uint32_t>(a * ipa + j / 2)},
                     n);
        for (int q = 0; q < 2 && j + q < particles; ++q) {
          Lane& x = b->px[a * particles + j + q];
          Lane& y = b->py[a * particles + j + q];
          for (int l = 0; l < L; ++l) {
            x[l] = mu.x() + (f(0, 0) * n[2 * q][l] + f(0, 1) * n[2 * q + 1][l]);
            y[l] = mu.y() + (f(1, 0) * n[2 * q][l] + f(1, 1) * n[2 * q + 1][l]);
          }
        }
      }
    }
  }

  Lane rx = Broadcast(input_.robot.x()), ry = Broadcast(input_.robot.y());
  Lane rt = Broadcast(input_.robot.z());
  Lane total = Broadcast(0.0);
  const double inv_noise = 1.0 / params_.mppi.noise_variance;
  for (int k = 0; k < horizon; ++k) {
    // Controls of the lanes (padding lanes repeat the last sample).
    Lane ux, uy;
    for (int l = 0; l < L; ++l) {
      const int m = m0 + std::min(l, count - 1);
      ux[l] = samples.ux(m, k);
      uy[l] = samples.uy(m, k);
    }
    // Agents step with the robot where it is now.
    if (ecut) {
      for (int a = 0; a < agents; ++a) {
        if (!b->diverged[a]) {
          // Every lane's agent is on the shared trajectory (robot far away)
          // until a lane's robot comes within attention range of a point
          // whose mode decides the step: then the block goes its own way.
          bool near = false;
          if (switching != Switching::kNever) {
            const Sigma2& shared = shared_sigma_[k][a];
            const int points = switching == Switching::kMean ? 1 : kSigma2;
            for (int i = 0; i < points; ++i) {
              const Eigen::Vector2d p =
                  switching == Switching::kMean ? shared_mean_[k][a] : shared[i];
              for (int l = 0; l < L; ++l) {
                const double tx = rx[l] - p.x(), ty = ry[l] - p.y();
                near |= tx * tx + ty * ty <= attention_range2_;
              }
            }
          }
          if (!near) {
            jittered += shared_repaired_[k][a] ? count : 0;
            continue;
          }
          b->diverged[a] = 1;
          for (int i = 0; i < kSigma2; ++i) {
            b->sx[a * kSigma2 + i] = Broadcast(shared_sigma_[k][a][i].x());
            b->sy[a * kSigma2 + i] = Broadcast(shared_sigma_[k][a][i].y());
          }
        }
        EcutAgentStep(b, a, rx.v, ry.v, switching, count, &jittered);
      }
    } else if (monte_carlo) {
      for (int a = 0; a < agents; ++a) {
        for (int j = 0; j < particles; j += 2) {
          Lane n[4];
          NormalsLanes({input_.seed, input_.iteration, sample0, static_cast<std::uint32_t>(k + 1),
                        RngPurpose::kParticleStep, static_cast<std::uint32_t>(a * ipa + j / 2)},
                       n);
          for (int q = 0; q < 2 && j + q < particles; ++q) {
            Lane& x = b->px[a * particles + j + q];
            Lane& y = b->py[a * particles + j + q];
            Lane vx, vy, var;
            AgentVelocity(x.v, y.v, rx.v, ry.v, true, vx.v, vy.v, var.v);
            for (int l = 0; l < L; ++l) {
              const double sd = std::sqrt(var[l]);
              x[l] += dt * (vx[l] + sd * n[2 * q][l]);
              y[l] += dt * (vy[l] + sd * n[2 * q + 1][l]);
            }
          }
        }
      }
    }
    // Robot step.
    if (params_.robot.kind == RobotKind::kSingleIntegrator) {
      for (int l = 0; l < L; ++l) {
        rx[l] += dt * ux[l];
        ry[l] += dt * uy[l];
      }
    } else {
      for (int l = 0; l < L; ++l) {
        const Eigen::Vector3d x =
            RobotStep(RobotKind::kUnicycle, {rx[l], ry[l], rt[l]}, {ux[l], uy[l]}, dt);
        rx[l] = x.x();
        ry[l] = x.y();
        rt[l] = x.z();
      }
    }
    // Stage cost at the new state.
    const double radii = cost.robot_radius + cost.agent_radius;
    for (int a = 0; a < agents; ++a) {
      Lane& lcb = b->lcb[a];
      if (monte_carlo) {
        const double wk = 1.0 / particles;
        Lane mu = Broadcast(0.0), var = Broadcast(0.0);
        for (int j = 0; j < particles; ++j) {
          const Lane& x = b->px[a * particles + j];
          const Lane& y = b->py[a * particles + j];
          for (int l = 0; l < L; ++l) {
            const double dx = rx[l] - x[l], dy = ry[l] - y[l];
            mu[l] += wk * (std::sqrt(dx * dx + dy * dy) - radii);
          }
        }
        for (int j = 0; j < particles; ++j) {
          const Lane& x = b->px[a * particles + j];
          const Lane& y = b->py[a * particles + j];
          for (int l = 0; l < L; ++l) {
            const double dx = rx[l] - x[l], dy = ry[l] - y[l];
            const double e = (std::sqrt(dx * dx + dy * dy) - radii) - mu[l];
            var[l] += wk * e * e;
          }
        }
        for (int l = 0; l < L; ++l) {
          lcb[l] = mu[l] - cost.risk_alpha * std::sqrt(std::max(var[l], 0.0));
        }
      } else {
        // The lanes' own points, or the points all lanes share (broadcast).
        double px[kSigma2][L], py[kSigma2][L];
        if (ecut && b->diverged[a]) {
          for (int i = 0; i < kSigma2; ++i) {
            for (int l = 0; l < L; ++l) {
              px[i][l] = b->sx[a * kSigma2 + i][l];
              py[i][l] = b->sy[a * kSigma2 + i][l];
            }
          }
        } else {
          const Sigma2& p = ecut ? shared_sigma_[k + 1][a] : cv_sigma_[k][a];
          for (int i = 0; i < kSigma2; ++i) {
            for (int l = 0; l < L; ++l) {
              px[i][l] = p[i].x();
              py[i][l] = p[i].y();
            }
          }
        }
        for (int l = 0; l < L; ++l) {
          double d[kSigma2];
          double mu = 0.0;
          for (int i = 0; i < kSigma2; ++i) {
            const double dx = rx[l] - px[i][l], dy = ry[l] - py[i][l];
            d[i] = std::sqrt(dx * dx + dy * dy) - radii;
            mu += sigma_w[i] * d[i];
          }
          double var = 0.0;
          for (int i = 0; i < kSigma2; ++i) var += sigma_w[i] * (d[i] - mu) * (d[i] - mu);
          lcb[l] = mu - cost.risk_alpha * std::sqrt(std::max(var, 0.0));
        }
      }
    }
    Lane qh = Broadcast(0.0);
    if (agents > 0) {
      if (cost.risk_form == RiskForm::kMin) {
        for (int l = 0; l < L; ++l) {
          double lo = b->lcb[0][l];
          for (int a = 1; a < agents; ++a) lo = std::min(lo, b->lcb[a][l]);
          qh[l] = cost.agent_weight / std::max(lo, cost.barrier_floor);
        }
      } else {
        const double wa = cost.agent_weight / agents;
        for (int a = 0; a < agents; ++a) {
          for (int l = 0; l < L; ++l) qh[l] += wa / std::max(b->lcb[a][l], cost.barrier_floor);
        }
      }
    }
    if (!obstacles_.empty()) {
      Lane clear = Broadcast(std::numeric_limits<double>::infinity());
      for (const Circle& c : obstacles_) {
        const double sub = cost.obstacle_center_distance ? 0.0 : c.radius;
        for (int l = 0; l < L; ++l) {
          const double dx = rx[l] - c.center.x(), dy = ry[l] - c.center.y();
          clear[l] = std::min(clear[l], (std::sqrt(dx * dx + dy * dy) - sub) - cost.robot_radius);
        }
      }
      for (int l = 0; l < L; ++l)
        qh[l] += cost.obstacle_weight / std::max(clear[l], cost.barrier_floor);
    }
    const double vkx = input_.nominal(0, k) * inv_noise, vky = input_.nominal(1, k) * inv_noise;
    for (int l = 0; l < L; ++l) {
      const double gx = rx[l] - cost.goal.x(), gy = ry[l] - cost.goal.y();
      const double qc = cost.goal_weight * (gx * gx + gy * gy);
      const double qu = cost.control_weight * (vkx * ux[l] + vky * uy[l]);
      total[l] += qc + qh[l] + qu;
    }
  }
  for (int l = 0; l < count; ++l) {
    const double gx = rx[l] - cost.goal.x(), gy = ry[l] - cost.goal.y();
    costs[m0 + l] = total[l] + cost.goal_weight * (gx * gx + gy * gy);
  }
  if (stats != nullptr) stats->jittered += jittered;
}

}  // namespace sigmaplan
