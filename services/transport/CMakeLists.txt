# The vendor-neutral publish/subscribe layer and its backends. Each backend
# is its own library: both vendors' generated headers have the same paths
# ("geometry_msgs/msg/Twist.h"), so no translation unit may see both trees.
# The layer links them PRIVATE: its users see neither.
# The Participant base (its ROS 2 node announcement) and the readers' own
# delivery threads, shared by the backends.
sigmaplan_add_library(sigmaplan_transport_base SOURCES participant.cc delivery_thread.cc DEPS Eigen3::Eigen Threads::Threads)
sigmaplan_add_library(sigmaplan_transport_fastdds
  SOURCES fastdds/fastdds_participant.cc fastdds/fastdds_convert.cc fastdds/cdr_bounds.cc
  DEPS sigmaplan_transport_base sigmaplan_msgs_fastdds Eigen3::Eigen Threads::Threads)
sigmaplan_add_library(sigmaplan_transport SOURCES transport.cc
  DEPS sigmaplan_transport_base Eigen3::Eigen Threads::Threads)
target_link_libraries(sigmaplan_transport PRIVATE sigmaplan_transport_fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  sigmaplan_add_library(sigmaplan_transport_cyclonedds
    SOURCES cyclonedds/cyclonedds_participant.cc cyclonedds/cyclonedds_convert.cc
            cyclonedds/cyclonedds_decode.cc
    DEPS sigmaplan_transport_base sigmaplan_msgs_cyclonedds Eigen3::Eigen Threads::Threads)
  target_link_libraries(sigmaplan_transport PRIVATE sigmaplan_transport_cyclonedds)
endif()
target_compile_definitions(sigmaplan_transport
  PRIVATE SIGMAPLAN_WITH_CYCLONEDDS=$<BOOL:${SIGMAPLAN_WITH_CYCLONEDDS}>)

# Its own target: the test cases share one DDS domain, so they must not run
# in parallel (RESOURCE_LOCK).
if(SIGMAPLAN_BUILD_TESTS)
  add_executable(transport_test test/transport_test.cc)
  target_compile_options(transport_test PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(transport_test PRIVATE sigmaplan_transport GTest::gtest GTest::gtest_main)
  gtest_discover_tests(transport_test DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120 RESOURCE_LOCK dds_domain_101)
  # Cyclone DDS uses domain 102 for a configuration error case.
  target_compile_definitions(transport_test PRIVATE SIGMAPLAN_TEST_DOMAIN=101
    SIGMAPLAN_LOOPBACK_PROFILE="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds_loopback.xml"
    SIGMAPLAN_CYCLONEDDS_LOOPBACK="${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds_loopback.xml")

  sigmaplan_add_test(delivery_thread_test SOURCES test/delivery_thread_test.cc
                     DEPS sigmaplan_transport_base)

  # The sequence-length walk of Fast DDS readers against the generated
  # serialiser (no DDS).
  sigmaplan_add_test(cdr_bounds_test SOURCES fastdds/test/cdr_bounds_test.cc
                     DEPS sigmaplan_transport_fastdds)

  if(SIGMAPLAN_WITH_CYCLONEDDS)
    # Cyclone DDS's reader path on Fast DDS's bytes, without a network.
    sigmaplan_add_test(cyclonedds_decode_test SOURCES test/cyclonedds_decode_test.cc
                       DEPS sigmaplan_transport_cyclonedds sigmaplan_transport_fastdds)
  endif()

  # Raw bytes from a Fast DDS writer to the readers of both backends (with
  # the backend: it uses the Fast DDS API itself).
  add_executable(malformed_cdr_test fastdds/test/malformed_cdr_test.cc)
  target_compile_options(malformed_cdr_test PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(malformed_cdr_test PRIVATE sigmaplan_transport sigmaplan_transport_fastdds
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(malformed_cdr_test DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 RESOURCE_LOCK dds_domain_103)
  target_compile_definitions(malformed_cdr_test PRIVATE SIGMAPLAN_TEST_DOMAIN=103
    SIGMAPLAN_LOOPBACK_PROFILE="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds_loopback.xml"
    SIGMAPLAN_CYCLONEDDS_LOOPBACK="${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds_loopback.xml")
endif()
