// ms per MPPI iteration for case 1 (10 agents, 2 obstacles, H = 40,
// dt = 0.05, 5 sigma points per agent), batched evaluator against the
// reference path in the same run, and how the batched cost per sample, step
// and agent scales. deploy/bench_rollouts.sh runs them and writes the
// summary table.
//   build/tests/benchmarks/sigmaplan_bench --benchmark_filter=Iteration
//   Iteration/<batched|float|reference>/<variant>/<M>/<threads>
//     (batched: in double; float: mppi.precision FLOAT)
//   Scaling/<agents>/<H>: ecut-aware in float, M = 2000, one thread
//   Hospital/<float|reference>/<M>/<threads>: case 2 (deploy/config/
//     hospital.pbtxt: unicycle, the map's distance field, the nearest 4 of 9
//     people predicted, H = 50, the local path of its own grid path) at the
//     robot's start
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "planner/global_path.h"
#include "planner/mppi.h"
#include "services/config/scenario_config.h"
#include "simulator/scenario.h"

namespace sigmaplan {
namespace {

const char* const kVariants[] = {"ecut-aware", "ecut-mean", "ecut-unaware",
                                 "mc-20",      "mc-100",    "const-velocity"};

void Run(benchmark::State& state, const PlannerParams& p, const Scenario& s,
         const std::vector<AgentBelief>& agents, const Eigen::Matrix2Xd& path = {}) {
  MppiPlanner planner(p, s.predictor_model, s.obstacles);
  if (path.cols() > 0) planner.SetPath(path);
  planner.Plan(s.robot_start, agents);  // warm-up: first-use allocations
  for (auto _ : state) {
    PlanResult r = planner.Plan(s.robot_start, agents);
    benchmark::DoNotOptimize(r.command);
  }
  const double samples = p.mppi.samples, steps = p.mppi.horizon;
  const double n = std::max<double>(1.0, static_cast<double>(agents.size()));
  state.counters["samples"] = samples;
  state.counters["threads"] = p.mppi.threads;
  // Wall time per (sample, step, agent) [s], printed with an SI prefix (n).
  state.counters["per_sample_step_agent"] =
      benchmark::Counter(samples * steps * n, benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
}

void Iteration(benchmark::State& state, bool reference,
               RolloutPrecision precision = RolloutPrecision::kDouble) {
  const Scenario s = Case1PaperScenario();
  PlannerParams p = s.planner;
  p.prediction = ParsePredictionVariant(kVariants[state.range(0)]);
  p.mppi.samples = static_cast<int>(state.range(1));
  p.mppi.threads = static_cast<int>(state.range(2));
  p.mppi.reference_evaluator = reference;
  p.mppi.precision = precision;
  const bool single = precision == RolloutPrecision::kFloat;
  if (single && p.prediction.variant == PredictionVariant::kEcutMean) {
    state.SkipWithError("float rollouts do not support ecut-mean (ValidatePlannerParams)");
    return;
  }
  state.SetLabel(std::string(kVariants[state.range(0)]) +
                 (reference ? " reference" : (single ? " batched float" : " batched")));
  Run(state, p, s, StartBeliefs(s));
}

void Batched(benchmark::State& state) { Iteration(state, false); }
void Reference(benchmark::State& state) { Iteration(state, true); }
void BatchedFloat(benchmark::State& state) { Iteration(state, false, RolloutPrecision::kFloat); }

/// ecut-aware (0) and the Monte Carlo baselines mc-20 (3), mc-100 (4) over M
/// and 1 or 2 threads; the other variants at M = 500 and 2000.
void IterationArgs(benchmark::internal::Benchmark* b) {
  for (int v = 0; v < 6; ++v) {
    const bool full = v == 0 || v == 3 || v == 4;
    for (int m : {500, 2000, 5000, 10000, 20000}) {
      if (!full && m > 2000) continue;
      for (int threads : {1, 2}) b->Args({v, m, threads});
    }
  }
  b->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
}

/// Scaling of the batched ecut-aware cost (float) with the number of agents (the
/// case-1 crowd repeated, shifted 4 m per copy along y) and the horizon.
void Scaling(benchmark::State& state) {
  const Scenario s = Case1PaperScenario();
  PlannerParams p = s.planner;
  p.prediction = ParsePredictionVariant("ecut-aware");
  p.mppi.precision = RolloutPrecision::kFloat;
  p.mppi.samples = 2000;
  p.mppi.horizon = static_cast<int>(state.range(1));
  const std::vector<AgentBelief> crowd = StartBeliefs(s);
  std::vector<AgentBelief> agents;
  for (int i = 0; static_cast<int>(agents.size()) < state.range(0); ++i) {
    AgentBelief b = crowd[i % crowd.size()];
    b.mean.y() += 4.0 * static_cast<double>(i / crowd.size());
    agents.push_back(b);
  }
  state.SetLabel("ecut-aware batched float, " + std::to_string(agents.size()) + " agents, H " +
                 std::to_string(p.mppi.horizon));
  Run(state, p, s, agents);
}

void ScalingArgs(benchmark::internal::Benchmark* b) {
  for (int agents : {1, 5, 10, 20, 40}) b->Args({agents, 40});
  for (int horizon : {10, 20, 80}) b->Args({10, horizon});
  b->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
}

/// Case 2 at the robot's start, float batched (0) or the reference (1),
/// with the local path the episode's first period follows.
void Hospital(benchmark::State& state) {
  const Scenario s = LoadScenarioFile(SIGMAPLAN_SOURCE_DIR "/deploy/config/hospital.pbtxt");
  PlannerParams p = s.planner;
  p.mppi.reference_evaluator = state.range(0) == 1;
  p.mppi.samples = static_cast<int>(state.range(1));
  p.mppi.threads = static_cast<int>(state.range(2));
  PathFollower follower(p.path_following, p.cost.robot_radius, s.obstacles, p.cost.map.get());
  std::string error;
  if (!follower.PlanPath(s.robot_start.head<2>(), p.cost.goal, &error)) {
    state.SkipWithError(("no grid path: " + error).c_str());
    return;
  }
  state.SetLabel(std::string("case 2 ecut-aware ") +
                 (p.mppi.reference_evaluator ? "reference" : "batched float"));
  Run(state, p, s, StartBeliefs(s), follower.Update(s.robot_start.head<2>()));
}

void HospitalArgs(benchmark::internal::Benchmark* b) {
  for (int reference : {0, 1}) {
    for (int m : {500, 2000, 10000}) {
      for (int threads : {1, 2}) b->Args({reference, m, threads});
    }
  }
  b->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
}

BENCHMARK(Batched)->Name("Iteration/batched")->Apply(IterationArgs);
BENCHMARK(BatchedFloat)->Name("Iteration/float")->Apply(IterationArgs);
BENCHMARK(Reference)->Name("Iteration/reference")->Apply(IterationArgs);
BENCHMARK(Scaling)->Name("Scaling")->Apply(ScalingArgs);
BENCHMARK(Hospital)->Name("Hospital")->Apply(HospitalArgs);

}  // namespace
}  // namespace sigmaplan

BENCHMARK_MAIN();
