#include "planner/rollout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "planner/counter_rng.h"
#include "planner/robot_model.h"

namespace sigmaplan {
namespace {

Eigen::Vector2d ParticleMean(const std::vector<Eigen::Vector2d>& cloud) {
  return std::accumulate(cloud.begin(), cloud.end(), Eigen::Vector2d(Eigen::Vector2d::Zero())) /
         static_cast<double>(cloud.size());
}

}  // namespace

Switching SwitchingOf(PredictionVariant v) {
  switch (v) {
    case PredictionVariant::kEcutMean:
      return Switching::kMean;
    case PredictionVariant::kEcutUnaware:
      return Switching::kNever;
    default:
      return Switching::kPerSigmaPoint;
  }
}

Sigma2 BeliefSigmaPoints(const AgentBelief& belief, const UtWeights& weights, bool diagonal) {
  Eigen::Matrix2d cov = belief.cov;
  if (diagonal) cov(0, 1) = cov(1, 0) = 0.0;
  return SigmaPoints2(belief.mean, cov, weights, nullptr);
}

AgentMoments ConstVelocityMoments(const AgentBelief& belief, int steps, double dt,
                                  const PredictionConfig& prediction) {
  return {belief.mean + steps * dt * belief.velocity,
          belief.cov + steps * prediction.cv_variance_per_step * Eigen::Matrix2d::Identity()};
}

AgentBelief PredictedBelief(const AgentBelief& belief, double seconds, double dt,
                            const PredictionConfig& prediction) {
  AgentBelief b = belief;
  b.mean += seconds * belief.velocity;
  b.cov += (seconds / dt) * prediction.cv_variance_per_step * Eigen::Matrix2d::Identity();
  return b;
}

void SampleControls(const PlannerParams& params, const Eigen::Matrix2Xd& nominal,
                    std::uint64_t seed, std::uint32_t iteration, int begin, int end,
                    ControlSamples* out) {
  const MppiParams& mppi = params.mppi;
  const double sd = std::sqrt(mppi.noise_variance);
  const double clip = mppi.clip_noise ? mppi.noise_clip : std::numeric_limits<double>::infinity();
  const double max_x = params.robot.u_max.x(), max_y = params.robot.u_max.y();
  const double rho = mppi.noise_correlation;
  const double innovation = std::sqrt(1.0 - rho * rho);  // 1 for white noise
  // Lanes of consecutive samples (the words of Normals4, draws 0 and 1).
  constexpr int kN = kSampleLanes;
  for (int m0 = begin; m0 < end; m0 += kN) {
    const int count = std::min(kN, end - m0);
    double ex[kN] = {}, ey[kN] = {};  // each lane's noise of the step before
    for (int k = 0; k < mppi.horizon; ++k) {
      const double nx = nominal(0, k), ny = nominal(1, k);
      const double scale = k == 0 ? sd : sd * innovation;
      double n0[kN], n1[kN];
      NormalPairLanes<kN>({seed, iteration, static_cast<std::uint32_t>(m0),
                           static_cast<std::uint32_t>(k), RngPurpose::kControl, 0},
                          n0, n1);
      for (int l = 0; l < count; ++l) {
        // With rho = 0 this is the white draw sd * n itself (0 * e + x == x).
        ex[l] = fast::Clamp(rho * ex[l] + scale * n0[l], -clip, clip);
        ey[l] = fast::Clamp(rho * ey[l] + scale * n1[l], -clip, clip);
        out->ux(m0 + l, k) = fast::Clamp(nx + ex[l], -max_x, max_x);
        out->uy(m0 + l, k) = fast::Clamp(ny + ey[l], -max_y, max_y);
      }
    }
  }
}

void PathTrackingControls(const PlannerParams& params, const Eigen::Vector3d& robot,
                          const Eigen::Matrix2Xd& path, int m, ControlSamples* out) {
  std::vector<Eigen::Vector2d> points(path.cols());
  for (int i = 0; i < path.cols(); ++i) points[i] = path.col(i);
  GlobalPath local(std::move(points));
  const RobotParams& robot_params = params.robot;
  const double dt = params.mppi.dt;
  Eigen::Vector3d x = robot;
  for (int k = 0; k < params.mppi.horizon; ++k) {
    local.Advance(x.head<2>(), 4.0 * kTrackingLookahead);
    const Eigen::Vector2d d = local.At(local.progress() + kTrackingLookahead) - x.head<2>();
    const double dist = d.norm();
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    if (robot_params.kind == RobotKind::kSingleIntegrator) {
      if (dist > 0.0) u = d * (std::min(robot_params.u_max.minCoeff(), dist / dt) / dist);
    } else {
      const double error = std::remainder(std::atan2(d.y(), d.x()) - x(2), 2.0 * M_PI);
      u.y() = 2.0 * error;  // [1/s]: omega's gain on the heading error
      u.x() = std::abs(error) < 0.5 * M_PI
                  ? std::min(robot_params.u_max.x() * std::cos(error), dist / dt)
                  : 0.0;
    }
    u = ClipControl(robot_params, u);
    out->ux(m, k) = u.x();
    out->uy(m, k) = u.y();
    x = RobotStep(robot_params.kind, x, u, dt);
  }
}

double DistanceLcb(const CostParams& cost, double agent_radius, const Eigen::Vector2d& p_robot,
                   const Eigen::Vector2d* points, const double* weights, int count) {
  constexpr int kMaxStack = 256;
  double stack[kMaxStack];
  std::vector<double> heap;
  double* d = stack;
  if (count > kMaxStack) {
    heap.resize(count);
    d = heap.data();
  }
  const double radii = cost.robot_radius + agent_radius;
  double mu = 0.0;
  for (int i = 0; i < count; ++i) {
    d[i] = (p_robot - points[i]).norm() - radii;
    mu += weights[i] * d[i];
  }
  double var = 0.0;
  for (int i = 0; i < count; ++i) var += weights[i] * (d[i] - mu) * (d[i] - mu);
  return mu - cost.risk_alpha * std::sqrt(std::max(var, 0.0));
}

double ObstacleClearance(const CostParams& cost, const std::vector<Circle>& obstacles,
                         const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : obstacles) {
    const double dc = (p - c.center).norm();
    best = std::min(best, (cost.obstacle_center_distance ? dc : dc - c.radius) - cost.robot_radius);
  }
  if (cost.map) best = std::min(best, cost.map->Distance(p) - cost.robot_radius);
  return best;
}

namespace {

/// weight * risk_discount^k (the weight itself when undiscounted).
double DiscountedAt(const CostParams& cost, double weight, int k) {
  return cost.risk_discount == 1.0 ? weight : weight * std::pow(cost.risk_discount, k);
}

}  // namespace

double AgentWeightAt(const CostParams& cost, int k) {
  return DiscountedAt(cost, cost.agent_weight, k);
}

double ObstructionWeightAt(const CostParams& cost, int k) {
  return DiscountedAt(cost, cost.obstruction_weight, k);
}

double SafetyCost(const CostParams& cost, const std::vector<double>& lcbs, double clearance,
                  double agent_weight) {
  // w (1 - d/R)² / d with d floored, zero beyond R = barrier_range: w / d
  // near the body, value and slope zero at R (with R infinite: w / d exactly).
  const double inv_range = 1.0 / cost.barrier_range;
  auto barrier = [&](double w, double d) {
    const double floored = std::max(d, cost.barrier_floor);
    const double t = std::max(1.0 - floored * inv_range, 0.0);
    return w * t * t / floored;
  };
  double q = 0.0;
  if (!lcbs.empty()) {
    if (cost.risk_form == RiskForm::kMin) {
      q += barrier(agent_weight, *std::min_element(lcbs.begin(), lcbs.end()));
    } else {
      const double w = agent_weight / static_cast<double>(lcbs.size());
      for (double l : lcbs) q += barrier(w, l);
    }
  }
  if (std::isfinite(clearance)) q += barrier(cost.obstacle_weight, clearance);
  return q;
}

void PredictedAgents(const RolloutInput& input, int max_predicted,
                     std::vector<std::size_t>* order, std::vector<char>* predicted) {
  const std::size_t n = input.agents.size();
  if (max_predicted <= 0 || n <= static_cast<std::size_t>(max_predicted)) {
    predicted->assign(n, 1);
    return;
  }
  order->resize(n);
  for (std::size_t a = 0; a < n; ++a) (*order)[a] = a;
  const Eigen::Vector2d robot = input.robot.head<2>();
  std::stable_sort(order->begin(), order->end(), [&](std::size_t a, std::size_t b) {
    return (input.agents[a].mean - robot).squaredNorm() <
           (input.agents[b].mean - robot).squaredNorm();
  });
  predicted->assign(n, 0);
  for (int k = 0; k < max_predicted; ++k) (*predicted)[(*order)[k]] = 1;
}

RolloutEvaluator::RolloutEvaluator(const PlannerParams& params, const AgentModelParams& model,
                                   std::vector<Circle> obstacles)
    : params_(params), model_(model), obstacles_(std::move(obstacles)) {
  ValidatePlannerParams(params_);
  ValidateAgentModel(model_);
  weights_ = ComputeUtWeights(2, params_.prediction.ut);
  noise_inverse_ = Eigen::Matrix2d::Identity() / params_.mppi.noise_variance;
  // Made here for the configured goal: copies share it.
  goal_field_ = MakeGoalField(params_.cost, obstacles_, params_.cost.goal);
}

PredictionContext RolloutEvaluator::Context(int agent) const {
  const AgentModelParams* model = agent_models_.empty() ? &model_ : &agent_models_[agent];
  return {model, &obstacles_, params_.cost.map.get(), weights_, params_.mppi.dt,
          params_.prediction.diagonal_covariance};
}

namespace {

GoalFieldParams FieldParams(const CostParams& cost) {
  GoalFieldParams field;
  field.resolution = cost.geodesic_resolution;
  field.inflation = cost.robot_radius + cost.geodesic_clearance;
  return field;
}

}  // namespace

std::shared_ptr<const GoalField> MakeGoalField(const CostParams& cost,
                                               const std::vector<Circle>& obstacles,
                                               const Eigen::Vector2d& goal) {
  if (!cost.geodesic_goal) return nullptr;
  return std::make_shared<const GoalField>(goal, obstacles, FieldParams(cost), cost.map.get());
}

bool GoalFieldFits(const CostParams& cost, const std::vector<Circle>& obstacles,
                   const Eigen::Vector2d& goal) {
  return !cost.geodesic_goal ||
         GoalField::Nodes(goal, obstacles, FieldParams(cost), cost.map.get()) <= kMaxGoalFieldNodes;
}

std::shared_ptr<const GoalField> UpdateGoalField(std::shared_ptr<const GoalField> current,
                                                 const CostParams& cost,
                                                 const std::vector<Circle>& obstacles,
                                                 const Eigen::Vector2d& goal) {
  if (current != nullptr && current->goal() == goal) return current;
  return MakeGoalField(cost, obstacles, goal);
}

void RolloutEvaluator::SetGoal(const Eigen::Vector2d& goal, const Eigen::Matrix2Xd& path) {
  params_.cost.goal = goal;
  has_path_ = path.cols() > 0;
  if (has_path_) {
    path_distance_.Set(path);  // the goal field, unused meanwhile, is kept for later goals
  } else {
    goal_field_ = UpdateGoalField(std::move(goal_field_), params_.cost, obstacles_, goal);
  }
}

void RolloutEvaluator::SetInput(const RolloutInput& input) {
  input_ = input;
  SetGoal(input.goal, input.path);
  initial_sigma_.clear();
  for (const AgentBelief& b : input_.agents) {
    initial_sigma_.push_back(
        BeliefSigmaPoints(b, weights_, params_.prediction.diagonal_covariance));
  }
  PredictedAgents(input_, params_.prediction.max_predicted, &order_, &predicted_);
  if (params_.prediction.nominal_from_belief) {
    agent_models_.resize(input_.agents.size(), model_);
    for (size_t a = 0; a < input_.agents.size(); ++a) {
      agent_models_[a].u_nominal = input_.agents[a].velocity;
    }
  }
}

double RolloutEvaluator::EvaluateSample(const ControlSamples& samples, int m, RolloutTrace* trace,
                                        RepairStats* stats) const {
  const PredictionConfig& pred = params_.prediction;
  const CostParams& cost = params_.cost;
  const int horizon = params_.mppi.horizon;
  const int agents = static_cast<int>(input_.agents.size());
  const double dt = params_.mppi.dt;
  const UtWeights& w = weights_;
  const std::array<double, kSigma2> sigma_weights{w.mean0, w.other, w.other, w.other, w.other};
  const bool monte_carlo = pred.variant == PredictionVariant::kMonteCarlo;
  const int particles = pred.mc_particles;
  const auto sample = static_cast<std::uint32_t>(m);
  const PolylineDistance<double>* path = has_path_ ? &path_distance_ : nullptr;
  const double path_weight = params_.path_following.weight;

  // Per-agent state: sigma points (ECUT and const-velocity) or particles (MC).
  std::vector<Sigma2> sigma = initial_sigma_;
  std::vector<std::vector<Eigen::Vector2d>> cloud;
  std::vector<double> normals;
  if (monte_carlo) {
    cloud.resize(agents);
    normals.resize(2 * particles + 4);
    for (int a = 0; a < agents; ++a) {
      const Eigen::Matrix2d l = RobustCholesky2(input_.agents[a].cov, stats);
      FillNormals({input_.seed, input_.iteration, sample, 0, RngPurpose::kParticleInit,
                   static_cast<std::uint32_t>(a * ParticleIndicesPerAgent(particles))},
                  2 * particles, normals.data());
      cloud[a].resize(particles);
      for (int j = 0; j < particles; ++j) {
        cloud[a][j] =
            input_.agents[a].mean + l * Eigen::Vector2d(normals[2 * j], normals[2 * j + 1]);
      }
    }
  }
  const std::vector<double> particle_weights(monte_carlo ? particles : 0, 1.0 / particles);

  if (trace != nullptr) {
    *trace = RolloutTrace{};
    trace->robot.push_back(input_.robot);
  }
  std::vector<Eigen::Vector2d> means(agents), others;
  std::vector<double> lcbs(agents);
  Eigen::Vector3d x = input_.robot;
  double total = 0.0;
  for (int k = 0; k < horizon; ++k) {
    const Eigen::Vector2d p_robot = x.head<2>();
    if (model_.agent_repulsion) {
      for (int a = 0; a < agents; ++a) {
        means[a] = monte_carlo ? ParticleMean(cloud[a]) : SigmaMean2(sigma[a], w);
      }
    }
    std::vector<AgentMoments> moments(trace != nullptr ? agents : 0);
    for (int a = 0; a < agents; ++a) {
      if (!predicted_[a]) {  // a static obstacle: its belief as it is
        if (trace != nullptr) moments[a] = {input_.agents[a].mean, input_.agents[a].cov};
        continue;
      }
      others.clear();
      if (model_.agent_repulsion) {
        for (int b = 0; b < agents; ++b) {
          if (b != a) others.push_back(means[b]);
        }
      }
      AgentMoments mom;
      switch (pred.variant) {
        case PredictionVariant::kMonteCarlo:
          FillNormals({input_.seed, input_.iteration, sample, static_cast<std::uint32_t>(k + 1),
                       RngPurpose::kParticleStep,
                       static_cast<std::uint32_t>(a * ParticleIndicesPerAgent(particles))},
                      2 * particles, normals.data());
          ParticleStep(Context(a), p_robot, others, normals.data(), &cloud[a]);
          break;
        case PredictionVariant::kConstVelocity: {
          mom = ConstVelocityMoments(input_.agents[a], k + 1, dt, pred);
          sigma[a] = SigmaPoints2(mom.mean, mom.cov, w, stats);
          break;
        }
        default:
          sigma[a] = EcutStep(Context(a), SwitchingOf(pred.variant), sigma[a], p_robot, others,
                              &mom, nullptr, stats);
      }
      if (trace != nullptr) {
        if (monte_carlo) {
          const Eigen::Vector2d mu = ParticleMean(cloud[a]);
          Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
          for (const auto& p : cloud[a]) c += (p - mu) * (p - mu).transpose() / particles;
          mom = {mu, c};
        }
        moments[a] = mom;
      }
    }
    const Eigen::Vector2d u = samples.At(m, k);
    x = RobotStep(params_.robot.kind, x, u, dt);
    const Eigen::Vector2d p_next = x.head<2>();
    for (int a = 0; a < agents; ++a) {
      const double radius = AgentRadius(cost, input_.agents[a]);
      lcbs[a] = monte_carlo ? DistanceLcb(cost, radius, p_next, cloud[a].data(),
                                          particle_weights.data(), particles)
                            : DistanceLcb(cost, radius, p_next, sigma[a].data(),
                                          sigma_weights.data(), kSigma2);
    }
    const double qc = GoalAndPathCost(cost, goal_field_.get(), path_weight, path, p_next);
    double qh =
        SafetyCost(cost, lcbs, ObstacleClearance(cost, obstacles_, p_next), AgentWeightAt(cost, k));
    if (cost.obstruction_weight * input_.obstruction_scale > 0.0) {
      double obstruction = 0.0;
      for (int a = 0; a < agents; ++a) {
        const Eigen::Vector2d mean =
            monte_carlo ? ParticleMean(cloud[a]) : SigmaMean2(sigma[a], w);
        const Eigen::Vector2d t = p_next - mean;
        const Eigen::Vector2d& way = Context(a).model->u_nominal;
        obstruction += Obstruction(t.x(), t.y(), way.x(), way.y(), model_.influence_radius);
      }
      qh += input_.obstruction_scale * ObstructionWeightAt(cost, k) * obstruction;
    }
    const double qu = cost.control_weight * input_.nominal.col(k).dot(noise_inverse_ * u);
    total += qc + qh + qu;
    if (trace != nullptr) {
      trace->robot.push_back(x);
      trace->agents.push_back(std::move(moments));
      if (!monte_carlo) trace->sigma_points.push_back(sigma);
      trace->min_lcb.push_back(lcbs.empty() ? std::numeric_limits<double>::infinity()
                                            : *std::min_element(lcbs.begin(), lcbs.end()));
      trace->goal_cost += qc;
      trace->safety_cost += qh;
      trace->control_cost += qu;
    }
  }
  const double terminal = GoalAndPathCost(cost, goal_field_.get(), path_weight, path, x.head<2>());
  if (trace != nullptr) trace->goal_cost += terminal;
  return total + terminal;
}

void RolloutEvaluator::Evaluate(const ControlSamples& samples, int begin, int end, double* costs,
                                RepairStats* stats) const {
  for (int m = begin; m < end; ++m) costs[m] = EvaluateSample(samples, m, nullptr, stats);
}

}  // namespace sigmaplan
