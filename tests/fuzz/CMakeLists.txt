# Fuzz harnesses (label fuzz). Each harness is built two ways:
# * always, with corpus_main.cc: fuzz_<name>_corpus runs the committed corpus
#   (tests/fuzz/corpus/<name>) once, a regression test in every build;
# * with SIGMAPLAN_FUZZ=ON (clang; deploy/fuzz.sh): fuzz_<name> is a libFuzzer
#   binary, and the test fuzz_<name> fuzzes for SIGMAPLAN_FUZZ_SECONDS from
#   that corpus (new inputs go to the build tree, not the source tree).
set(SIGMAPLAN_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz test fuzzes (SIGMAPLAN_FUZZ)")
set(corpus_root ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# sigmaplan_fuzz(NAME SOURCE DEPS... ): the two builds of one harness. Its
# corpus is corpus/NAME, or corpus/${corpus_of_NAME} where that is set.
function(sigmaplan_fuzz name source)
  set(deps ${ARGN})
  set(corpus ${name})
  if(DEFINED corpus_of_${name})
    set(corpus ${corpus_of_${name}})
  endif()
  add_executable(fuzz_${name}_corpus ${source} corpus_main.cc)
  target_compile_options(fuzz_${name}_corpus PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(fuzz_${name}_corpus PRIVATE ${deps})
  add_test(NAME fuzz_${name}_corpus
    COMMAND fuzz_${name}_corpus ${corpus_root}/${corpus})
  set_tests_properties(fuzz_${name}_corpus PROPERTIES TIMEOUT 120 LABELS fuzz)
  if(SIGMAPLAN_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE ${SIGMAPLAN_WARNINGS})
    target_link_libraries(fuzz_${name} PRIVATE ${deps})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
    add_test(NAME fuzz_${name}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
              $<TARGET_FILE:fuzz_${name}> -max_total_time=${SIGMAPLAN_FUZZ_SECONDS} -timeout=10
              -rss_limit_mb=2048 -print_final_stats=1 ${work} ${corpus_root}/${corpus})
    set_tests_properties(fuzz_${name} PROPERTIES
      TIMEOUT 600 LABELS fuzz FIXTURES_REQUIRED fuzz_${name}_dir)
    add_test(NAME fuzz_${name}_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${work})
    set_tests_properties(fuzz_${name}_dir PROPERTIES FIXTURES_SETUP fuzz_${name}_dir LABELS fuzz)
  endif()
endfunction()

sigmaplan_fuzz(wire fuzz_wire.cc sigmaplan_transport_fastdds)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  # The same samples through Cyclone DDS's reader path.
  set(corpus_of_wire_cyclonedds wire)
  sigmaplan_fuzz(wire_cyclonedds fuzz_wire_cyclonedds.cc sigmaplan_transport_cyclonedds)
endif()
sigmaplan_fuzz(scenario fuzz_scenario.cc sigmaplan_config)
sigmaplan_fuzz(pipeline fuzz_pipeline.cc sigmaplan_config)
sigmaplan_fuzz(bag_metadata fuzz_bag_metadata.cc sigmaplan_bag)
foreach(t fuzz_pipeline_corpus fuzz_pipeline)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE
      SIGMAPLAN_FUZZ_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt")
  endif()
endforeach()

add_executable(write_wire_seeds write_wire_seeds.cc)
target_compile_options(write_wire_seeds PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(write_wire_seeds PRIVATE sigmaplan_transport_fastdds)
