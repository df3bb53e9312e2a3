# rosbag2 bags (ROS 2 Humble's sqlite3 format) and the tools around them:
# sigmaplan-record (records a DDS domain) and sigmaplan-bag (info, print,
# export, play).

find_package(SQLite3 REQUIRED)

# The format alone: no DDS, no ROS (SQLite and a small YAML reader).
sigmaplan_add_library(sigmaplan_bag
  SOURCES bag.cc yaml.cc
  DEPS SQLite::SQLite3)

# Bags of the project's messages: the topic table, decoding and encoding with
# the Fast DDS type support, text and CSV forms, recording and playing.
sigmaplan_add_library(sigmaplan_bag_tools
  SOURCES topics.cc codec.cc recorder.cc player.cc tool_flags.cc
  DEPS sigmaplan_bag sigmaplan_transport sigmaplan_transport_fastdds sigmaplan_node
       sigmaplan_config sigmaplan_tools_common Threads::Threads)

add_executable(sigmaplan-record record_main.cc)
target_compile_options(sigmaplan-record PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(sigmaplan-record PRIVATE sigmaplan_bag_tools)

add_executable(sigmaplan-bag bag_main.cc)
target_compile_options(sigmaplan-bag PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(sigmaplan-bag PRIVATE sigmaplan_bag_tools)

if(SIGMAPLAN_BUILD_TESTS)
  # Known messages for the tests (fixed points of the wire round trip).
  sigmaplan_add_library(sigmaplan_bag_samples
    SOURCES test/sample_messages.cc
    DEPS sigmaplan_bag_tools)

  sigmaplan_add_test(bag_test
    SOURCES test/bag_test.cc
    DEPS sigmaplan_bag_samples SQLite::SQLite3)

  add_executable(bag_sample_tool test/bag_sample_tool.cc)
  target_compile_options(bag_sample_tool PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(bag_sample_tool PRIVATE sigmaplan_bag_samples)

  # Flags, exit codes and the read-only commands on sample and damaged bags
  # (no DDS).
  add_test(NAME bag_cli_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh
            $<TARGET_FILE:sigmaplan-bag> $<TARGET_FILE:sigmaplan-record>
            $<TARGET_FILE:bag_sample_tool>)
  set_tests_properties(bag_cli_test PROPERTIES TIMEOUT 120)
endif()
