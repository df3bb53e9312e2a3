# DDS Security keystore checks (shell, openssl, python3 standard library; nothing to build).
#   security_keystore: deploy/security/make_keystore.sh makes the SROS2 layout, valid
#                      certificates and signatures, and exactly the grants of the table
#   security_dds:      Cyclone DDS (ctypes) and Fast DDS (fast-discovery-server) accept the
#                      enclaves and enforce the grants; skipped (77) without either
add_test(NAME security_keystore
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/keystore_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(security_keystore PROPERTIES LABELS security TIMEOUT 120)

add_test(NAME security_dds
  COMMAND ${SIGMAPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dds_security_test.py ${PROJECT_SOURCE_DIR} 161)
set_tests_properties(security_dds PROPERTIES LABELS security TIMEOUT 120
                     SKIP_RETURN_CODE 77 RESOURCE_LOCK dds_domain_161)
