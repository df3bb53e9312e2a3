# IDL / .msg consistency checks (python3 standard library only; nothing to build).
#   idl_msg_mirror:          idl/dds is in the ROS 2 wire form and idl/ros2/sigmaplan_msgs mirrors it
#   idl_msg_mirror_selftest: the checker catches renamed fields, changed types, dropped constants, ...
add_test(NAME idl_msg_mirror
  COMMAND ${SIGMAPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_msg_idl.py
          --idl-root ${PROJECT_SOURCE_DIR}/idl/dds
          --msg-root ${PROJECT_SOURCE_DIR}/idl/ros2/sigmaplan_msgs/msg)
add_test(NAME idl_msg_mirror_selftest
  COMMAND ${SIGMAPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_msg_idl_test.py
          --idl-root ${PROJECT_SOURCE_DIR}/idl/dds
          --msg-root ${PROJECT_SOURCE_DIR}/idl/ros2/sigmaplan_msgs/msg)
set_tests_properties(idl_msg_mirror idl_msg_mirror_selftest PROPERTIES LABELS idl TIMEOUT 120)
