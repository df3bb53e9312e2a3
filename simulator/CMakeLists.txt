sigmaplan_add_library(sigmaplan_simulator
  SOURCES scenario.cc episode.cc
  DEPS sigmaplan_planner)

sigmaplan_add_test(simulator_test
  SOURCES test/episode_test.cc
  DEPS sigmaplan_simulator)
