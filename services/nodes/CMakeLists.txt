# The processes: estimator, predictor (rollout worker), planner, simulator.
sigmaplan_add_library(sigmaplan_node
  SOURCES node.cc map_topic.cc shard_coordinator.cc tf_buffer.cc
  DEPS sigmaplan_transport sigmaplan_config sigmaplan_tools_common sigmaplan_planner)

# RViz markers of the planner and the predictor (pure functions, unit-tested).
sigmaplan_add_library(sigmaplan_node_markers
  SOURCES markers.cc
  DEPS sigmaplan_planner)

foreach(role estimator predictor planner sim)
  add_executable(sigmaplan-${role} ${role}_main.cc)
  target_compile_options(sigmaplan-${role} PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(sigmaplan-${role} PRIVATE sigmaplan_node sigmaplan_simulator)
endforeach()
target_link_libraries(sigmaplan-planner PRIVATE sigmaplan_node_markers)
target_link_libraries(sigmaplan-predictor PRIVATE sigmaplan_node_markers)

if(SIGMAPLAN_BUILD_TESTS)
  # Flags and exit codes of the four processes; every case exits before DDS starts.
  add_test(NAME nodes_cli_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh
            $<TARGET_FILE:sigmaplan-estimator> $<TARGET_FILE:sigmaplan-predictor>
            $<TARGET_FILE:sigmaplan-planner> $<TARGET_FILE:sigmaplan-sim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(nodes_cli_test PROPERTIES TIMEOUT 120)
endif()

sigmaplan_add_test(node_test
  SOURCES test/node_test.cc test/shard_coordinator_test.cc test/tf_buffer_test.cc
  DEPS sigmaplan_node)

sigmaplan_add_test(map_topic_test
  SOURCES test/map_topic_test.cc
  DEPS sigmaplan_node)
if(TARGET map_topic_test)
  target_compile_definitions(map_topic_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
endif()

sigmaplan_add_test(markers_test
  SOURCES test/markers_test.cc
  DEPS sigmaplan_node_markers)
