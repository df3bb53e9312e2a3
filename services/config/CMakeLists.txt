# Scenario files (text-format protobuf) and episode recordings.
# The domain structs are header-only aggregates: only their headers are used.
sigmaplan_add_library(sigmaplan_config
  SOURCES text_format_errors.cc scenario_config.cc scenario_family.cc recording.cc pipeline_config.cc
          map_file.cc
  DEPS sigmaplan_config_proto sigmaplan_planner sigmaplan_transport_base Eigen3::Eigen)

sigmaplan_add_test(scenario_config_test
  SOURCES test/scenario_config_test.cc
  DEPS sigmaplan_config)
if(TARGET scenario_config_test)
  get_filename_component(SIGMAPLAN_CONFIG_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  target_compile_definitions(scenario_config_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${SIGMAPLAN_CONFIG_REPO_ROOT}/deploy/config")
endif()

sigmaplan_add_test(scenario_family_test
  SOURCES test/scenario_family_test.cc
  DEPS sigmaplan_config)
if(TARGET scenario_family_test)
  target_compile_definitions(scenario_family_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
endif()

sigmaplan_add_test(map_file_test
  SOURCES test/map_file_test.cc
  DEPS sigmaplan_config sigmaplan_planner)
if(TARGET map_file_test)
  target_compile_definitions(map_file_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
endif()

sigmaplan_add_test(pipeline_config_test
  SOURCES test/pipeline_config_test.cc
  DEPS sigmaplan_config)
if(TARGET pipeline_config_test)
  get_filename_component(SIGMAPLAN_CONFIG_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  target_compile_definitions(pipeline_config_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${SIGMAPLAN_CONFIG_REPO_ROOT}/deploy/config")
endif()
