sigmaplan_add_library(sigmaplan_planner
  SOURCES params.cc rollout.cc rollout_batch.cc rollout_worker.cc mppi.cc thread_pool.cc
          goal_checker.cc goal_field.cc global_path.cc
  DEPS sigmaplan_predictor Eigen3::Eigen Threads::Threads)

sigmaplan_add_test(planner_test
  SOURCES test/counter_rng_test.cc test/rollout_test.cc test/mppi_test.cc
          test/thread_pool_test.cc test/goal_checker_test.cc test/goal_field_test.cc
          test/global_path_test.cc
  DEPS sigmaplan_planner)

# Its own binary: it replaces the global operator new to count allocations.
sigmaplan_add_test(planner_allocation_test
  SOURCES test/allocation_test.cc
  DEPS sigmaplan_planner)
if(TARGET planner_allocation_test)
  # Its operator new/delete are malloc/free, which GCC cannot see pair up.
  target_compile_options(planner_allocation_test PRIVATE -Wno-mismatched-new-delete)
endif()
