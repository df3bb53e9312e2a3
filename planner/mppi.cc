#include "planner/mppi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sigmaplan {

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kInvalidRobotState:
      return "invalid_robot_state";
    case PlanStatus::kInvalidBelief:
      return "invalid_belief";
    case PlanStatus::kNoFiniteCost:
      return "no_finite_cost";
  }
  return "unknown";
}

std::pair<double, double> FiniteRange(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return {lo, hi};
}

namespace {

/// exp(-(S - lo) * scale / lambda) into *weights; returns their sum.
double FillWeights(const std::vector<double>& costs, double lo, double scale, double lambda,
                   std::vector<double>* weights) {
  double sum = 0.0;
  for (size_t m = 0; m < costs.size(); ++m) {
    // A non-finite cost gets weight 0; the best finite sample has weight 1.
    // S - lo overflows to +inf for costs more than DBL_MAX apart; times a
    // scale that underflowed to 0 that is NaN: weight 0 as well.
    const double x = (costs[m] - lo) * scale / lambda;
    (*weights)[m] = std::isfinite(costs[m]) && !std::isnan(x) ? std::exp(-x) : 0.0;
    sum += (*weights)[m];
  }
  return sum;
}

/// The inverse temperature whose weights have an effective sample size
/// (sum w)² / sum w² of `target` (bisection on its logarithm: the size
/// grows as the temperature does). Costs within `range` of the best.
double InverseTemperatureForEss(const std::vector<double>& costs, double lo, double range,
                                double target, std::vector<double>* weights) {
  constexpr int kBisections = 20;  // over a factor of 1e9: within 2e-5 (relative) at the end
  double a = std::log(1e-3 / range), b = std::log(1e6 / range);  // ESS large at a, ~1 at b
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (a + b);
    const double sum = FillWeights(costs, lo, std::exp(mid), 1.0, weights);
    double squares = 0.0;
    for (double w : *weights) squares += w * w;
    (sum * sum / squares > target ? a : b) = mid;
  }
  return std::exp(0.5 * (a + b));
}

}  // namespace

double MppiWeights(const MppiParams& params, const std::vector<double>& costs,
                   std::vector<double>* weights) {
  const auto [lo, hi] = FiniteRange(costs);
  // Finite even for costs of opposite signs near DBL_MAX (a faulty worker).
  const double range = std::min(hi - lo, std::numeric_limits<double>::max());
  weights->resize(costs.size());
  if (params.target_ess > 0.0 && range > 0.0) {
    const double inverse_temperature = InverseTemperatureForEss(
        costs, lo, range, params.target_ess * static_cast<double>(costs.size()), weights);
    return FillWeights(costs, lo, inverse_temperature, 1.0, weights);
  }
  const double scale = params.normalize_costs ? (range > 0.0 ? 1.0 / range : 0.0) : 1.0;
  return FillWeights(costs, lo, scale, params.lambda, weights);  // >= 1 unless none is finite
}

namespace {

/// Empty if the input can be planned on, else what is wrong with it.
std::string CheckInput(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
                       PlanStatus* status) {
  if (!robot.allFinite()) {
    *status = PlanStatus::kInvalidRobotState;
    return "robot state is not finite";
  }
  for (size_t a = 0; a < agents.size(); ++a) {
    const AgentBelief& b = agents[a];
    const char* what = !b.mean.allFinite()        ? "mean"
                       : !b.cov.allFinite()       ? "covariance"
                       : !b.velocity.allFinite()  ? "velocity"
                       : !std::isfinite(b.radius) ? "radius"
                                                  : nullptr;
    if (what != nullptr) {
      *status = PlanStatus::kInvalidBelief;
      return "agents[" + std::to_string(a) + "]." + what + " is not finite";
    }
  }
  return {};
}

}  // namespace

MppiPlanner::MppiPlanner(const PlannerParams& params, const AgentModelParams& model,
                         std::vector<Circle> obstacles)
    : params_(params),
      worker_(params, model, std::move(obstacles)),
      goal_(params.cost.goal),
      model_nominal_(model.u_nominal),
      model_influence_(model.influence_radius) {
  costs_.resize(params_.mppi.samples);
  weighted_.resize(params_.mppi.horizon);
  // Off, or nobody's way known (each person's nominal velocity their own):
  // no ring, never a standoff.
  if (params_.cost.standoff.time > 0.0 && !params_.prediction.nominal_from_belief &&
      model_nominal_.norm() > 0.0) {
    trail_.resize(
        static_cast<std::size_t>(std::lround(params_.cost.standoff.time / params_.mppi.dt)) + 1);
  }
  Reset();
}

void MppiPlanner::UpdateStandoff(const Eigen::Vector2d& robot) {
  input_.obstruction_scale = 1.0;
  if (trail_.empty()) return;
  trail_[trail_next_] = robot;
  trail_next_ = (trail_next_ + 1) % trail_.size();
  trail_size_ = std::min(trail_size_ + 1, trail_.size());
  // Once full, trail_next_ is the oldest position, `time` seconds ago. A
  // standoff: the robot has not moved, and someone near it is held back.
  const StandoffParams& so = params_.cost.standoff;
  const double speed = model_nominal_.norm();
  const auto held_back = [&](const AgentBelief& b) {
    return (b.mean - robot).norm() < model_influence_ &&
           b.velocity.dot(model_nominal_) < so.held_back * speed * speed;
  };
  if (trail_size_ == trail_.size() && (robot - trail_[trail_next_]).norm() < so.distance &&
      std::any_of(input_.agents.begin(), input_.agents.end(), held_back)) {
    standoff_left_ = static_cast<int>(trail_.size()) - 1;
    input_.obstruction_scale = params_.cost.standoff.obstruction_gain;
  } else if (standoff_left_ > 0) {
    --standoff_left_;
    input_.obstruction_scale = params_.cost.standoff.obstruction_gain;
  }
}

void MppiPlanner::Reset() {
  nominal_ = params_.mppi.initial_control.replicate(1, params_.mppi.horizon);
  trail_size_ = 0;
  standoff_left_ = 0;
}

void MppiPlanner::ContinueFrom(const MppiPlanner& from) {
  if (from.nominal_.cols() != nominal_.cols()) {
    throw std::invalid_argument("ContinueFrom: horizon " + std::to_string(from.nominal_.cols()) +
                                ", expected " + std::to_string(nominal_.cols()));
  }
  nominal_ = from.nominal_;
  goal_ = from.goal_;
  path_ = from.path_;
  iteration_ = from.iteration_;
  if (from.trail_.size() == trail_.size()) {  // the same standoff parameters
    trail_ = from.trail_;
    trail_next_ = from.trail_next_;
    trail_size_ = from.trail_size_;
    standoff_left_ = from.standoff_left_;
  }
}

bool MppiPlanner::WarmUp(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
                         const std::function<bool()>& cancelled) {
  const std::uint32_t iteration = iteration_;
  const Eigen::Matrix2Xd nominal = nominal_;
  const std::size_t trail_next = trail_next_, trail_size = trail_size_;
  const int standoff_left = standoff_left_;
  const Eigen::Vector2d overwritten = trail_.empty() ? Eigen::Vector2d::Zero() : trail_[trail_next];
  PlanResult scratch;
  bool done = true;
  if (Begin(robot, agents, &scratch)) {
    const int samples = params_.mppi.samples;
    for (int begin = 0; begin < samples && done; begin += kWarmUpChunk) {
      done = !(cancelled && cancelled());
      if (done) EvaluateLocal(begin, std::min(begin + kWarmUpChunk, samples), &scratch);
    }
    if (done) Finish(&scratch);
  }
  iteration_ = iteration;
  nominal_ = nominal;
  if (!trail_.empty()) trail_[trail_next] = overwritten;
  trail_next_ = trail_next;
  trail_size_ = trail_size;
  standoff_left_ = standoff_left;
  return done;
}

PlanResult MppiPlanner::Plan(const Eigen::Vector3d& robot,
                             const std::vector<AgentBelief>& agents) {
  PlanResult result;
  Plan(robot, agents, &result);
  return result;
}

void MppiPlanner::Plan(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
                       PlanResult* result) {
  if (Begin(robot, agents, result)) {
    EvaluateLocal(0, params_.mppi.samples, result);
    Finish(result);
  }
}

bool MppiPlanner::Begin(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
                        PlanResult* result) {
  const MppiParams& mppi = params_.mppi;
  // Field by field: the plan keeps its storage.
  result->status = PlanStatus::kOk;
  result->message.clear();
  result->non_finite_costs = 0;
  result->command.setZero();
  result->min_cost = 0.0;
  result->effective_samples = 0.0;
  result->repairs = RepairStats{};
  result->iteration = iteration_++;
  result->message = CheckInput(robot, agents, &result->status);
  if (result->status != PlanStatus::kOk) {
    result->plan = nominal_;
    return false;  // zero command: stop; nominal untouched
  }
  // Assigned in place: the vectors keep their storage.
  input_.robot = robot;
  input_.agents = agents;
  UpdateStandoff(robot.head<2>());
  input_.nominal = nominal_;
  input_.goal = RolloutGoal();
  input_.path = path_;
  input_.seed = mppi.seed;
  input_.iteration = result->iteration;
  worker_.SetInput(input_, 0, mppi.samples);
  return true;
}

void MppiPlanner::EvaluateLocal(int begin, int end, PlanResult* result) {
  worker_.Evaluate(begin, end, costs_.data(), &result->repairs);
}

void MppiPlanner::SetCosts(int begin, int end, const double* costs) {
  std::copy(costs, costs + (end - begin), costs_.begin() + begin);
}

void MppiPlanner::Finish(PlanResult* result) {
  const MppiParams& mppi = params_.mppi;
  const ControlSamples& samples = worker_.samples();
  const double sum = MppiWeights(mppi, costs_, &weights_);
  result->non_finite_costs = static_cast<int>(
      std::count_if(costs_.begin(), costs_.end(), [](double c) { return !std::isfinite(c); }));
  if (!(sum > 0.0)) {
    result->status = PlanStatus::kNoFiniteCost;
    result->message = "all " + std::to_string(mppi.samples) + " sampled costs are not finite";
    result->plan = nominal_;
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> w(weights_.data(), mppi.samples);
  result->plan.resize(2, mppi.horizon);
  weighted_.noalias() = samples.ux.matrix().transpose() * w;
  result->plan.row(0) = weighted_.transpose() / sum;
  weighted_.noalias() = samples.uy.matrix().transpose() * w;
  result->plan.row(1) = weighted_.transpose() / sum;
  result->min_cost = *std::min_element(costs_.begin(), costs_.end(), [](double a, double b) {
    return std::isfinite(a) && (!std::isfinite(b) || a < b);
  });
  result->effective_samples = sum * sum / w.squaredNorm();
  result->command = result->plan.col(0);

  // Warm start: shift one step, repeat the last control.
  const int h = mppi.horizon;
  nominal_.leftCols(h - 1) = result->plan.rightCols(h - 1);
  nominal_.col(h - 1) = result->plan.col(h - 1);
}

RolloutTrace MppiPlanner::Predict(const Eigen::Vector3d& robot,
                                  const std::vector<AgentBelief>& agents,
                                  const Eigen::Matrix2Xd& controls) const {
  RolloutEvaluator evaluator = worker_.reference();
  evaluator.SetInput({robot, agents, controls, RolloutGoal(), params_.mppi.seed, iteration_, path_});
  ControlSamples one;
  one.ux = controls.row(0).array();
  one.uy = controls.row(1).array();
  RolloutTrace trace;
  evaluator.EvaluateSample(one, 0, &trace, nullptr);
  return trace;
}

}  // namespace sigmaplan
