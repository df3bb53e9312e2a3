#include "planner/params.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "predictor/param_check.h"

namespace sigmaplan {
namespace {

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

PredictionConfig ParsePredictionVariant(const std::string& name) {
  PredictionConfig c;
  if (name == "ecut-aware") {
    c.variant = PredictionVariant::kEcutAware;
  } else if (name == "ecut-mean") {
    c.variant = PredictionVariant::kEcutMean;
  } else if (name == "ecut-unaware") {
    c.variant = PredictionVariant::kEcutUnaware;
  } else if (name == "const-velocity") {
    c.variant = PredictionVariant::kConstVelocity;
  } else if (name.rfind("mc-", 0) == 0 && name.size() > 3 &&
             name.find_first_not_of("0123456789", 3) == std::string::npos && name.size() < 10 &&
             std::stoi(name.substr(3)) > 0) {
    c.variant = PredictionVariant::kMonteCarlo;
    c.mc_particles = std::stoi(name.substr(3));
  } else {
    throw std::invalid_argument("unknown prediction variant '" + name +
                                "': expected ecut-aware, ecut-mean, ecut-unaware, "
                                "const-velocity or mc-K with K a positive integer");
  }
  return c;
}

std::string VariantName(const PredictionConfig& c) {
  switch (c.variant) {
    case PredictionVariant::kEcutAware:
      return "ecut-aware";
    case PredictionVariant::kEcutMean:
      return "ecut-mean";
    case PredictionVariant::kEcutUnaware:
      return "ecut-unaware";
    case PredictionVariant::kMonteCarlo:
      return "mc-" + std::to_string(c.mc_particles);
    case PredictionVariant::kConstVelocity:
      return "const-velocity";
  }
  return "unknown";
}

void ValidatePlannerParams(const PlannerParams& p) {
  const MppiParams& m = p.mppi;
  RequireParam(m.samples > 0 && m.samples <= kMaxSamples, "mppi.samples",
               "in [1, 1000000]", m.samples);
  RequireParam(m.horizon > 0 && m.horizon <= kMaxHorizon, "mppi.horizon", "in [1, 1000]",
               m.horizon);
  const double sample_bytes = 16.0 * m.samples * m.horizon;
  RequireParam(sample_bytes <= kMaxSampleBytes, "mppi.samples * mppi.horizon",
               ("at most 2^28: the control samples alone would take " +
                std::to_string(static_cast<long long>(sample_bytes / (1 << 20))) +
                " MiB, more than 4 GiB")
                   .c_str(),
               static_cast<long long>(m.samples) * m.horizon);
  RequireParam(Positive(m.dt), "mppi.dt", "> 0", m.dt);
  RequireParam(Positive(m.noise_variance), "mppi.noise_variance", "> 0", m.noise_variance);
  RequireParam(Positive(m.noise_clip), "mppi.noise_clip", "> 0", m.noise_clip);
  RequireParam(Positive(m.lambda), "mppi.lambda", "> 0", m.lambda);
  RequireParam(std::isfinite(m.noise_correlation) && m.noise_correlation >= 0.0 &&
                   m.noise_correlation < 1.0,
               "mppi.noise_correlation", "in [0, 1) (0: white noise)", m.noise_correlation);
  RequireParam(std::isfinite(m.target_ess) && m.target_ess >= 0.0 && m.target_ess < 1.0,
               "mppi.target_ess", "in [0, 1) (0: off)", m.target_ess);
  RequireParam(m.initial_control.allFinite(), "mppi.initial_control", "finite",
               m.initial_control.norm());
  RequireParam(m.threads >= 0 && m.threads <= kMaxThreads, "mppi.threads",
               "in [0, 256] (0: one per core)", m.threads);
  const CostParams& c = p.cost;
  RequireParam(c.goal.allFinite(), "cost.goal", "finite", c.goal.norm());
  RequireParam(NonNegative(c.goal_weight), "cost.goal_weight", ">= 0", c.goal_weight);
  RequireParam(NonNegative(c.agent_weight), "cost.agent_weight", ">= 0", c.agent_weight);
  RequireParam(NonNegative(c.obstacle_weight), "cost.obstacle_weight", ">= 0", c.obstacle_weight);
  RequireParam(NonNegative(c.risk_alpha), "cost.risk_alpha", ">= 0", c.risk_alpha);
  RequireParam(NonNegative(c.robot_radius), "cost.robot_radius", ">= 0", c.robot_radius);
  RequireParam(NonNegative(c.agent_radius), "cost.agent_radius", ">= 0", c.agent_radius);
  RequireParam(Positive(c.barrier_floor), "cost.barrier_floor", "> 0", c.barrier_floor);
  RequireParam(c.barrier_range > 0.0, "cost.barrier_range", "> 0", c.barrier_range);
  RequireParam(std::isfinite(c.risk_discount) && c.risk_discount > 0.0 && c.risk_discount <= 1.0,
               "cost.risk_discount", "in (0, 1]", c.risk_discount);
  RequireParam(NonNegative(c.obstruction_weight), "cost.obstruction_weight", ">= 0",
               c.obstruction_weight);
  RequireParam(NonNegative(c.standoff.time) && c.standoff.time / m.dt <= kMaxStandoffSteps,
               "cost.standoff.time", ">= 0 and at most 100000 mppi.dt", c.standoff.time);
  RequireParam(Positive(c.standoff.distance), "cost.standoff.distance", "> 0", c.standoff.distance);
  RequireParam(std::isfinite(c.standoff.obstruction_gain) && c.standoff.obstruction_gain >= 1.0,
               "cost.standoff.obstruction_gain", "finite and >= 1", c.standoff.obstruction_gain);
  RequireParam(std::isfinite(c.standoff.held_back) && c.standoff.held_back > 0.0 &&
                   c.standoff.held_back <= 1.0,
               "cost.standoff.held_back", "in (0, 1]", c.standoff.held_back);
  RequireParam(Positive(c.geodesic_resolution), "cost.geodesic_resolution", "> 0", c.geodesic_resolution);
  RequireParam(NonNegative(c.geodesic_clearance), "cost.geodesic_clearance", ">= 0", c.geodesic_clearance);
  ValidatePathFollowingParams(p.path_following);
  RequireParam(NonNegative(c.control_weight), "cost.control_weight", ">= 0", c.control_weight);
  RequireParam(p.robot.u_max.allFinite() && (p.robot.u_max.array() > 0).all(), "robot.u_max",
               "finite and > 0", p.robot.u_max.minCoeff());
  const PredictionConfig& pr = p.prediction;
  RequireParam(pr.mc_particles > 0 && pr.mc_particles < (1 << 20), "prediction.mc_particles",
               "in [1, 2^20)", pr.mc_particles);
  RequireParam(NonNegative(pr.cv_variance_per_step), "prediction.cv_variance_per_step", ">= 0",
               pr.cv_variance_per_step);
  RequireParam(pr.max_predicted >= 0, "prediction.max_predicted", ">= 0", pr.max_predicted);
  RequireParam(Positive(pr.ut.alpha), "prediction.ut.alpha", "> 0", pr.ut.alpha);
  RequireParam(std::isfinite(pr.ut.beta), "prediction.ut.beta", "finite", pr.ut.beta);
  RequireParam(std::isfinite(pr.ut.kappa), "prediction.ut.kappa", "finite", pr.ut.kappa);
  if (m.precision == RolloutPrecision::kFloat && pr.variant == PredictionVariant::kEcutMean) {
    // Measured on the rollout tests' problem: moving every belief 1e-6 m
    // changes the reference's ecut-mean costs by up to 2.5 %, so float
    // rounding cannot stay within 1e-4 (ecut-aware: 1.1e-5).
    throw std::invalid_argument(
        "mppi.precision float is not supported with prediction ecut-mean: its costs are too "
        "sensitive to rounding (use precision double)");
  }
}

int RolloutThreads(const MppiParams& mppi) {
  if (mppi.threads > 0) return mppi.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace sigmaplan
