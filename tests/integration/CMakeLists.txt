# Cross-process tests: real processes on loopback, each test on its own DDS
# domain, in three vendor configurations (lib.sh): Fast DDS only, Cyclone DDS
# only, and mixed. PROCESSORS 2: a pipeline test has the machine to itself
# under `ctest -j2` (its real-time checks need the CPU).
add_executable(inject_detections inject_detections.cc)
target_compile_options(inject_detections PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(inject_detections PRIVATE sigmaplan_node)
add_executable(goal_client goal_client.cc)
target_compile_options(goal_client PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(goal_client PRIVATE sigmaplan_node)
add_executable(path_client path_client.cc)
target_compile_options(path_client PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(path_client PRIVATE sigmaplan_node)
add_executable(map_server map_server.cc)
target_compile_options(map_server PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(map_server PRIVATE sigmaplan_node)
add_executable(map_client map_client.cc)
target_compile_options(map_client PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(map_client PRIVATE sigmaplan_node)
add_executable(inject_plans inject_plans.cc)
target_compile_options(inject_plans PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(inject_plans PRIVATE sigmaplan_node)
add_executable(flood flood.cc)
target_compile_options(flood PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(flood PRIVATE sigmaplan_node)
add_executable(security_probe security_probe.cc)
target_compile_options(security_probe PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(security_probe PRIVATE sigmaplan_node)
add_executable(lossy_link lossy_link.cc)
target_compile_options(lossy_link PRIVATE ${SIGMAPLAN_WARNINGS})
# Raw bytes on every topic: it uses the Fast DDS API itself (a byte-copying
# type under each real type name), and the backend's encoder and decoder.
add_executable(raw_inject raw_inject.cc)
target_compile_options(raw_inject PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(raw_inject PRIVATE sigmaplan_node sigmaplan_transport_fastdds)
add_executable(lying_worker lying_worker.cc)
target_compile_options(lying_worker PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(lying_worker PRIVATE sigmaplan_node sigmaplan_planner sigmaplan_simulator)

# pipeline_test(NAME SCRIPT DOMAIN VENDORS [PROPERTY VALUE...]): an
# integration test running SCRIPT (build dir, source dir, DDS domain,
# vendors), 300 s, 2 processors, and any further properties.
function(pipeline_test name script domain vendors)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${domain} ${vendors})
  set_tests_properties(${name} PROPERTIES
    TIMEOUT 300 PROCESSORS 2 LABELS integration ${ARGN})
endfunction()
# pipeline_tests_per_vendor(PREFIX SCRIPT FIRST_DOMAIN VENDORS...):
# PREFIX_<vendors> for each vendor configuration, on consecutive domains.
function(pipeline_tests_per_vendor prefix script domain)
  foreach(vendors ${ARGN})
    pipeline_test(${prefix}_${vendors} ${script} ${domain} ${vendors})
    math(EXPR domain "${domain} + 1")
  endforeach()
endfunction()
set(loopback_tests lockstep worker_kill estimator_kill planner_kill malformed_detections goal
    lying_worker second_planner flood estimator_pause)
set(vendor_configs fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  list(APPEND vendor_configs cyclonedds mixed)
endif()
set(first_domain_fastdds 111)
set(first_domain_cyclonedds 131)
set(first_domain_mixed 141)
foreach(vendors ${vendor_configs})
  set(domain ${first_domain_${vendors}})
  foreach(test ${loopback_tests})
    pipeline_test(pipeline_${vendors}_${test} ${test}_test.sh ${domain} ${vendors})
    math(EXPR domain "${domain} + 1")
  endforeach()
endforeach()
# DDS Security (deploy/security/): a secured pipeline per vendor (mixed
# vendors are not supported secured: docs/FAULTS.md).
set(domain 121)
foreach(vendors ${vendor_configs})
  if(NOT vendors STREQUAL "mixed")
    add_test(NAME pipeline_${vendors}_security
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR} ${domain} ${vendors})
    set_tests_properties(pipeline_${vendors}_security PROPERTIES
      TIMEOUT 300 PROCESSORS 2 LABELS "integration;security")
    math(EXPR domain "${domain} + 1")
  endif()
endforeach()
# Two hosts as network namespaces (Fast DDS: fixed peers and a discovery
# server; with Cyclone DDS also mixed vendors); skipped (77) where
# namespaces cannot be made.
# The worker-id test runs the planner on Cyclone DDS where it is built (its
# samples name their writer by handle only).
set(two_hosts_vendors fastdds)
set(worker_id_vendors fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  set(two_hosts_vendors mixed)
  set(worker_id_vendors cyclonedds)
endif()
pipeline_test(pipeline_two_hosts two_hosts_test.sh 129 ${two_hosts_vendors} SKIP_RETURN_CODE 77)
# A lossy, delaying link (tests/integration/lossy_link.cc) between the
# perception host and the planning host; skipped (77) like the above.
pipeline_test(pipeline_lossy_link lossy_link_test.sh 178 fastdds SKIP_RETURN_CODE 77)
# Large, well-formed global plans flooding the planner while it plans: the
# control path keeps its rate and latency (Fast DDS, domain 186).
pipeline_test(pipeline_large_samples large_samples_test.sh 186 fastdds)
# Two pipelines in two ROS 2 namespaces on one domain (domains 188, 189).
set(namespace_vendors fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  list(APPEND namespace_vendors cyclonedds)
endif()
pipeline_tests_per_vendor(pipeline_namespace namespace_test.sh 188 ${namespace_vendors})
# Malformed and adversarial samples on every topic while the pipeline runs
# (raw_inject): Fast DDS only, and with Cyclone DDS built also mixed (the
# simulator and the estimator read on Cyclone DDS the raw bytes a Fast DDS
# writer sends). Domains 176 and 177.
set(raw_bytes_vendors fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  list(APPEND raw_bytes_vendors mixed)
endif()
pipeline_tests_per_vendor(pipeline_raw_bytes raw_bytes_test.sh 176 ${raw_bytes_vendors})
# tf: odometry in an odom frame offset from the world, taken back through
# /tf_static by the planner (the simulator on one vendor, the planner on the
# other where both are built).
pipeline_test(pipeline_tf tf_test.sh 127 ${two_hosts_vendors})
# A worker id taken by a second, live worker: refused.
pipeline_test(pipeline_worker_id worker_id_test.sh 128 ${worker_id_vendors})
# Path following: the planner's own grid path, then a stand-in global
# planner's path on `plan` (both vendors where built).
pipeline_test(pipeline_path path_test.sh 130 ${two_hosts_vendors})
# The map on `map`: a stand-in map server's map with a wall the planner's
# scenario does not have, taken by the planner (map_from_topic) and its
# worker; the simulator, whose world has the wall, then publishes its own
# map, which a late reader gets. Fast DDS, and mixed vendors where Cyclone
# DDS is built (domains 179 and 180).
pipeline_tests_per_vendor(pipeline_map map_test.sh 179 ${raw_bytes_vendors})
# map_from_topic met by the simulator's map, which the scenario has already
# (domain 181).
pipeline_test(pipeline_map_same map_same_test.sh 181 fastdds)
# At the goal the planner gives way to a person walking into the robot
# (domain 185).
pipeline_test(pipeline_give_way give_way_test.sh 185 fastdds)
# Recording (services/bag): sigmaplan-bag play -> sigmaplan-record of known
# messages on each backend and across the two; and the real-time pipeline
# recorded for 3 s.
set(domain 171)
set(record_pairs "fastdds fastdds")
if(SIGMAPLAN_WITH_CYCLONEDDS)
  list(APPEND record_pairs "cyclonedds cyclonedds" "fastdds cyclonedds" "cyclonedds fastdds")
endif()
foreach(pair ${record_pairs})
  separate_arguments(backends UNIX_COMMAND "${pair}")
  list(GET backends 0 player)
  list(GET backends 1 recorder)
  add_test(NAME record_${player}_to_${recorder}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${domain} ${player} ${recorder})
  set_tests_properties(record_${player}_to_${recorder} PROPERTIES
    TIMEOUT 120 LABELS integration)
  math(EXPR domain "${domain} + 1")
endforeach()
set(record_pipeline_vendors fastdds)
set(record_pipeline_recorder fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  set(record_pipeline_vendors mixed)
  set(record_pipeline_recorder cyclonedds)
endif()
add_test(NAME pipeline_record
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_pipeline_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} 175 ${record_pipeline_vendors} ${record_pipeline_recorder})
set_tests_properties(pipeline_record PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS integration)
