cmake_minimum_required(VERSION 3.20)
# C: the Cyclone DDS type support that idlc generates.
project(sigmaplan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SIGMAPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SIGMAPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SIGMAPLAN_WITH_CYCLONEDDS "Build the Cyclone DDS transport backend (idlc, libddsc)" ON)
set(SIGMAPLAN_SANITIZE "" CACHE STRING "Sanitizers: empty, address (ASan+UBSan) or thread")
set(SIGMAPLAN_MARCH "" CACHE STRING
    "Target CPU (-march=VALUE), e.g. x86-64-v3; empty: the compiler's portable default")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
if(SIGMAPLAN_WITH_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
  find_program(SIGMAPLAN_IDLC idlc REQUIRED)
endif()

# sigmaplan_idlc_library(TARGET IDL_ROOT OUT_ROOT IDL...): a static library of
# the Cyclone DDS C types idlc generates at build time from IDL files below
# IDL_ROOT, into the same relative folders below OUT_ROOT (the library's
# include root). `-x final` is idlc's default and what the IDL says anyway
# (@final: XCDR1, the one encoding Fast DDS 2.9 reads). Generated code: no
# project warnings; a SYSTEM include for its users.
function(sigmaplan_idlc_library target idl_root out_root)
  set(srcs)
  foreach(idl ${ARGN})
    file(RELATIVE_PATH rel ${idl_root} ${idl})
    get_filename_component(rel_dir ${rel} DIRECTORY)
    get_filename_component(stem ${idl} NAME_WE)
    set(out_dir ${out_root}/${rel_dir})
    add_custom_command(
      OUTPUT ${out_dir}/${stem}.c ${out_dir}/${stem}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${SIGMAPLAN_IDLC} -x final -I ${idl_root} -o ${out_dir} ${idl}
      # Included types are referenced, not regenerated: depend on all IDL.
      DEPENDS ${ARGN}
      COMMENT "idlc ${rel}"
      VERBATIM)
    list(APPEND srcs ${out_dir}/${stem}.c)
  endforeach()
  add_library(${target} STATIC ${srcs})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} SYSTEM PUBLIC ${out_root})
  target_link_libraries(${target} PUBLIC CycloneDDS::ddsc)
endfunction()

# Warnings as errors for project code only.
set(SIGMAPLAN_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor)
# errno from sqrt & co. is never read and floating-point traps are never
# enabled: without them the rollout lane loops if-convert and vectorise
# (results are unchanged). No FMA contraction, so that scalar and vector code
# (reference and batched rollouts, any -march) round the same way.
add_compile_options(-fno-math-errno -fno-trapping-math -ffp-contract=off)
# The batched rollouts vectorise with AVX2 (x86-64-v3) and not with the SSE2
# baseline, and run about 1.6x faster again with AVX-512 (x86-64-v4); results
# are the same bits on all three.
if(SIGMAPLAN_MARCH)
  add_compile_options(-march=${SIGMAPLAN_MARCH})
endif()
if(SIGMAPLAN_MARCH MATCHES "v4|native|avx512" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
  # GCC before 12.3 reports false '(maybe-)uninitialized' errors inside its
  # AVX-512 headers where Eigen uses them (GCC bug 105593): AVX-512 builds go
  # without these two warnings; AVX2 and portable builds keep them.
  list(APPEND SIGMAPLAN_WARNINGS -Wno-uninitialized -Wno-maybe-uninitialized)
endif()
if(SIGMAPLAN_SANITIZE)
  # Sanitizer instrumentation makes GCC 12 report false 'maybe-uninitialized'
  # warnings inside libstdc++ (std::regex, std::function).
  list(APPEND SIGMAPLAN_WARNINGS -Wno-maybe-uninitialized)
endif()
if(SIGMAPLAN_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(SIGMAPLAN_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()
# libFuzzer builds (clang; deploy/fuzz.sh): everything instrumented for
# coverage, ASan and UBSan; the harnesses link libFuzzer's main.
option(SIGMAPLAN_FUZZ "Build the fuzz harnesses with libFuzzer (needs clang)" OFF)
if(SIGMAPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SIGMAPLAN_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# sigmaplan_add_library(name SOURCES ... DEPS ...)
function(sigmaplan_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

if(SIGMAPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# sigmaplan_add_test(name SOURCES ... DEPS ...)
function(sigmaplan_add_test name)
  if(NOT SIGMAPLAN_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${SIGMAPLAN_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(predictor)
add_subdirectory(planner)
add_subdirectory(simulator)
add_subdirectory(idl)
add_subdirectory(services)
if(SIGMAPLAN_BUILD_TESTS)
  # The python3 of the checks in tests/ (standard library only).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(SIGMAPLAN_PYTHON3 ${Python3_EXECUTABLE})
  else()
    set(SIGMAPLAN_PYTHON3 python3)
  endif()
  add_subdirectory(tests/idl)
  add_subdirectory(tests/docs)
  add_subdirectory(tests/security)
  add_subdirectory(tests/integration)
  add_subdirectory(tests/wire)
  add_subdirectory(tests/layering)
  add_subdirectory(tests/suite)
  add_subdirectory(tests/fuzz)
endif()
if(SIGMAPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()
