# Wire-level ROS 2 interoperability (ros2_wire_test.sh): fake ROS 2 nodes
# on the raw vendor APIs, with their own IDL of the ROS 2 Humble messages
# (humble/*.idl, generated here at build time), talk to the real
# sigmaplan-sim and sigmaplan-planner, and read their ROS 2 graph
# announcements (ros_discovery_info). They link no project library.
set(wire_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/humble)
set(wire_idl_stems ros2_humble sigmaplan_detections rmw_dds_common)
set(wire_idls)
foreach(stem ${wire_idl_stems})
  list(APPEND wire_idls ${wire_idl_dir}/${stem}.idl)
endforeach()

# The checks on plain doubles, the options and the modes: shared by both.
add_library(ros2_wire_common STATIC wire_node.cc)
target_include_directories(ros2_wire_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ros2_wire_common PRIVATE ${SIGMAPLAN_WARNINGS})

# ---- Fast DDS: fastddsgen ----
find_program(SIGMAPLAN_FASTDDSGEN fastddsgen REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
set(wire_fastdds_out ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(wire_fastdds_hdrs)
set(wire_fastdds_srcs)
foreach(stem ${wire_idl_stems})
  list(APPEND wire_fastdds_hdrs ${wire_fastdds_out}/${stem}.h ${wire_fastdds_out}/${stem}PubSubTypes.h)
  list(APPEND wire_fastdds_srcs ${wire_fastdds_out}/${stem}.cxx
                                ${wire_fastdds_out}/${stem}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${wire_fastdds_hdrs} ${wire_fastdds_srcs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${wire_fastdds_out}
  COMMAND ${SIGMAPLAN_FASTDDSGEN} -I ${wire_idl_dir} -d ${wire_fastdds_out} -replace ${wire_idls}
  DEPENDS ${wire_idls}
  COMMENT "fastddsgen tests/wire/humble"
  VERBATIM)
# Generated code: no project warnings; SYSTEM include for the program.
add_library(ros2_wire_fastdds_types STATIC ${wire_fastdds_srcs})
target_include_directories(ros2_wire_fastdds_types SYSTEM PUBLIC ${wire_fastdds_out})
target_link_libraries(ros2_wire_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(ros2_wire_fastdds ros2_wire_fastdds.cc)
target_compile_options(ros2_wire_fastdds PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(ros2_wire_fastdds PRIVATE ros2_wire_common ros2_wire_fastdds_types)

# ---- Cyclone DDS: idlc (sigmaplan_idlc_library, top-level CMakeLists.txt) ----
if(SIGMAPLAN_WITH_CYCLONEDDS)
  sigmaplan_idlc_library(ros2_wire_cyclonedds_types ${wire_idl_dir}
                         ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds ${wire_idls})
  add_executable(ros2_wire_cyclonedds ros2_wire_cyclonedds.cc)
  target_compile_options(ros2_wire_cyclonedds PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(ros2_wire_cyclonedds PRIVATE ros2_wire_common ros2_wire_cyclonedds_types)
endif()

# ---- the tests: ros2_wire_<mode>_<vendor> on DDS domains 121-126, 151-153 ----
# ros2_wire_test.sh BUILD_DIR SOURCE_DIR DOMAIN VENDOR MODE [SERVICES_VENDOR]
function(ros2_wire_test name domain vendor mode services)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros2_wire_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${domain} ${vendor} ${mode} ${services})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 PROCESSORS 2 LABELS integration)
endfunction()
ros2_wire_test(ros2_wire_sim_fastdds 121 fastdds sim fastdds)
ros2_wire_test(ros2_wire_planner_fastdds 122 fastdds planner fastdds)
ros2_wire_test(ros2_wire_graph_fastdds 151 fastdds graph fastdds)
# A late reader of the simulator's map (its own IDL of nav_msgs/OccupancyGrid).
ros2_wire_test(ros2_wire_map_fastdds 182 fastdds map fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  ros2_wire_test(ros2_wire_sim_cyclonedds 123 cyclonedds sim cyclonedds)
  ros2_wire_test(ros2_wire_planner_cyclonedds 124 cyclonedds planner cyclonedds)
  # Across vendors: the fake node on Cyclone, the services on Fast DDS.
  ros2_wire_test(ros2_wire_sim_cyclonedds_to_fastdds 125 cyclonedds sim fastdds)
  ros2_wire_test(ros2_wire_planner_cyclonedds_to_fastdds 126 cyclonedds planner fastdds)
  ros2_wire_test(ros2_wire_graph_cyclonedds 152 cyclonedds graph cyclonedds)
  ros2_wire_test(ros2_wire_graph_cyclonedds_to_fastdds 153 cyclonedds graph fastdds)
  ros2_wire_test(ros2_wire_map_cyclonedds_to_fastdds 183 cyclonedds map fastdds)
  ros2_wire_test(ros2_wire_map_fastdds_to_cyclonedds 184 fastdds map cyclonedds)
endif()
