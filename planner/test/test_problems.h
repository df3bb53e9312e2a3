// Small fixed problems shared by the planner tests.
#pragma once

#include <vector>

#include "planner/params.h"
#include "planner/rollout.h"
#include "predictor/agent_model.h"

namespace sigmaplan::testing {

/// The case-1 world of docs/ALGORITHM.md §5: two obstacles, ten agents, robot and goal.
struct Case1Problem {
  PlannerParams params;
  AgentModelParams model;
  std::vector<Circle> obstacles{Circle{{1.5, 1.0}, 1.0}, Circle{{1.5, -3.5}, 1.0}};
  Eigen::Vector3d robot{2.7, 1.3, 0.0};
  std::vector<AgentBelief> agents;

  Case1Problem() {
    params.cost.goal = {-3.0, -2.0};
    model.noise_alpha = 4.0 / params.mppi.dt;
    const double starts[10][2] = {{-6.7, -1.5}, {-2.7, -0.7}, {-1.2, -1.6}, {-1.2, -0.6},
                                  {-1.2, -1.9}, {-0.7, -1.5}, {-0.7, -0.7}, {-0.2, -1.6},
                                  {-0.2, -0.6}, {-0.2, -1.9}};
    for (const auto& s : starts) {
      AgentBelief b;
      b.mean = {s[0], s[1]};
      b.cov = 0.05 * Eigen::Matrix2d::Identity();
      b.velocity = {3.0, 0.0};
      agents.push_back(b);
    }
  }

  RolloutInput Input(std::uint64_t seed, std::uint32_t iteration) const {
    return {robot, agents, params.mppi.initial_control.replicate(1, params.mppi.horizon),
            params.cost.goal, seed, iteration};
  }
};

inline ControlSamples MakeSamples(const PlannerParams& params, const RolloutInput& input) {
  ControlSamples s;
  s.ux.resize(params.mppi.samples, params.mppi.horizon);
  s.uy.resize(params.mppi.samples, params.mppi.horizon);
  SampleControls(params, input.nominal, input.seed, input.iteration, 0, params.mppi.samples, &s);
  return s;
}

}  // namespace sigmaplan::testing
