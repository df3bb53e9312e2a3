// No heap allocation inside an MPPI iteration after warm-up (issue 5): the
// global operator new of this test binary counts the allocations of the
// calling thread and of the pool's threads while a guard is armed.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>

#include "planner/mppi.h"
#include "planner/test/test_problems.h"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace sigmaplan {
namespace {

using testing::Case1Problem;

/// Allocations made while `f` runs.
template <class F>
long AllocationsOf(F f) {
  g_allocations = 0;
  g_armed = true;
  f();
  g_armed = false;
  return g_allocations.load();
}

struct AllocationCase {
  const char* variant;
  int threads;
  RolloutPrecision precision{RolloutPrecision::kDouble};
};

class NoAllocation : public ::testing::TestWithParam<AllocationCase> {};

TEST_P(NoAllocation, InAnIterationAfterWarmUp) {
  Case1Problem problem;
  problem.params.mppi.samples = 203;  // not a multiple of the lane width
  problem.params.mppi.threads = GetParam().threads;
  problem.params.prediction = ParsePredictionVariant(GetParam().variant);
  problem.params.mppi.precision = GetParam().precision;
  MppiPlanner planner(problem.params, problem.model, problem.obstacles);
  PlanResult result;
  planner.Plan(problem.robot, problem.agents, &result);  // warm-up
  planner.Plan(problem.robot, problem.agents, &result);
  Eigen::Vector3d robot = problem.robot;
  for (int i = 0; i < 3; ++i) {
    robot.head<2>() += 0.05 * result.command;  // a new state every iteration
    const long n = AllocationsOf([&] { planner.Plan(robot, problem.agents, &result); });
    EXPECT_EQ(n, 0) << GetParam().variant << ", " << GetParam().threads << " threads, iteration "
                    << i;
    ASSERT_EQ(result.status, PlanStatus::kOk);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, NoAllocation,
    ::testing::Values(AllocationCase{"ecut-aware", 1}, AllocationCase{"ecut-aware", 2},
                      AllocationCase{"ecut-mean", 2}, AllocationCase{"ecut-unaware", 2},
                      AllocationCase{"mc-20", 2}, AllocationCase{"const-velocity", 2},
                      AllocationCase{"ecut-aware", 2, RolloutPrecision::kFloat},
                      AllocationCase{"mc-20", 2, RolloutPrecision::kFloat}),
    [](const ::testing::TestParamInfo<AllocationCase>& p) {
      std::string name = p.param.variant;
      for (char& c : name) c = c == '-' ? '_' : c;
      const bool single = p.param.precision == RolloutPrecision::kFloat;
      return name + "_" + std::to_string(p.param.threads) + "_threads" + (single ? "_float" : "");
    });

// The guard itself counts: a vector's first growth is one allocation.
TEST(NoAllocation, TheGuardSeesAnAllocation) {
  std::vector<int> v;
  EXPECT_GE(AllocationsOf([&] { v.push_back(1); }), 1);
}

}  // namespace
}  // namespace sigmaplan
