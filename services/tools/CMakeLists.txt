# Command-line tools: sigmaplan-episode (one in-process episode) and sigmaplan-eval (the
# Monte Carlo comparison of prediction variants, docs/ALGORITHM.md §5).

# Shared by both tools: flag parsing, reports (statistics, summaries, CSVs),
# output directories, plot scripts, progress bar.
sigmaplan_add_library(sigmaplan_tools_common
  SOURCES cli.cc report.cc output.cc
  DEPS sigmaplan_config sigmaplan_simulator Threads::Threads)
# Default folder of the plot scripts (overridable at run time by SIGMAPLAN_PLOTS_DIR).
target_compile_definitions(sigmaplan_tools_common PRIVATE
  SIGMAPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sigmaplan-episode episode_main.cc)
target_compile_options(sigmaplan-episode PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(sigmaplan-episode PRIVATE sigmaplan_tools_common)

add_executable(sigmaplan-eval eval_main.cc)
target_compile_options(sigmaplan-eval PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(sigmaplan-eval PRIVATE sigmaplan_tools_common)

sigmaplan_add_test(tools_common_test
  SOURCES test/tools_common_test.cc
  DEPS sigmaplan_tools_common)
if(TARGET tools_common_test)
  target_compile_definitions(tools_common_test PRIVATE
    SIGMAPLAN_DEPLOY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
endif()

if(SIGMAPLAN_BUILD_TESTS)
  # End-to-end: flags, exit codes, one real episode and a 2x2 evaluation.
  add_test(NAME tools_cli_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh
            $<TARGET_FILE:sigmaplan-episode> $<TARGET_FILE:sigmaplan-eval> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools_cli_test PROPERTIES TIMEOUT 600)
  # --animation-data and deploy/plots/animate_episode.py: short episodes, GIFs, errors
  # (skipped without Debian's python3-matplotlib).
  add_test(NAME tools_animation_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/animation_test.sh
            $<TARGET_FILE:sigmaplan-episode> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools_animation_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
