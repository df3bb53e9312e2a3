# Documentation that stands alone (python3 standard library only; nothing to build).
#   docs_links:          every *.md of the repository links only to files (and headings) in it,
#                        and names no path that leaves it
#   docs_links_selftest: the checker fails on a missing file, a missing anchor, a link out of
#                        the repository, ...
add_test(NAME docs_links
  COMMAND ${SIGMAPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links_selftest
  COMMAND ${SIGMAPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py --self-test)
set_tests_properties(docs_links docs_links_selftest PROPERTIES LABELS docs TIMEOUT 60)
