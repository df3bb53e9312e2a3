# C++ code generated from the .proto files at build time (nothing generated is
# committed). Import paths are relative to the repository root, so a proto
# imports "idl/config/scenario.proto" and C++ includes
# "idl/config/scenario.pb.h".

get_filename_component(SIGMAPLAN_PROTO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(SIGMAPLAN_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(SIGMAPLAN_PROTOS
  config/scenario.proto
  config/recording.proto
  config/pipeline.proto
)

if(TARGET protobuf::protoc)
  set(SIGMAPLAN_PROTOC $<TARGET_FILE:protobuf::protoc>)
else()
  set(SIGMAPLAN_PROTOC ${Protobuf_PROTOC_EXECUTABLE})
endif()

set(SIGMAPLAN_PROTO_ABS)
set(SIGMAPLAN_PROTO_SRCS)
set(SIGMAPLAN_PROTO_HDRS)
foreach(proto ${SIGMAPLAN_PROTOS})
  list(APPEND SIGMAPLAN_PROTO_ABS ${CMAKE_CURRENT_SOURCE_DIR}/${proto})
endforeach()
foreach(proto ${SIGMAPLAN_PROTOS})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  set(src ${SIGMAPLAN_PROTO_OUT}/idl/${stem}.pb.cc)
  set(hdr ${SIGMAPLAN_PROTO_OUT}/idl/${stem}.pb.h)
  add_custom_command(
    OUTPUT ${src} ${hdr}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SIGMAPLAN_PROTO_OUT}
    COMMAND ${SIGMAPLAN_PROTOC}
            --proto_path=${SIGMAPLAN_PROTO_ROOT}
            --cpp_out=${SIGMAPLAN_PROTO_OUT}
            idl/${proto}
    WORKING_DIRECTORY ${SIGMAPLAN_PROTO_ROOT}
    # Imports are regenerated together: depend on every proto of the set.
    DEPENDS ${SIGMAPLAN_PROTO_ABS}
    COMMENT "protoc idl/${proto}"
    VERBATIM)
  list(APPEND SIGMAPLAN_PROTO_SRCS ${src})
  list(APPEND SIGMAPLAN_PROTO_HDRS ${hdr})
endforeach()

# Generated code: plain add_library, no project warnings / -Werror.
add_library(sigmaplan_config_proto STATIC ${SIGMAPLAN_PROTO_SRCS} ${SIGMAPLAN_PROTO_HDRS})
set_target_properties(sigmaplan_config_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
# SYSTEM: keeps warnings from generated headers out of project code that
# includes them with -Werror.
target_include_directories(sigmaplan_config_proto SYSTEM PUBLIC ${SIGMAPLAN_PROTO_OUT})
target_link_libraries(sigmaplan_config_proto PUBLIC protobuf::libprotobuf)

# DDS type support generated at build time from idl/dds/<pkg>/msg/*.idl
# (ROS 2 wire form: <pkg>::msg::dds_::<Type>_, @final, so XCDR1). C++ includes
# "<pkg>/msg/<Type>.h" and "<pkg>/msg/<Type>PubSubTypes.h".
find_program(SIGMAPLAN_FASTDDSGEN fastddsgen REQUIRED)
set(SIGMAPLAN_IDL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/dds)
set(SIGMAPLAN_FASTDDS_OUT ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
file(GLOB SIGMAPLAN_IDL_FILES CONFIGURE_DEPENDS ${SIGMAPLAN_IDL_ROOT}/*/msg/*.idl)
set(SIGMAPLAN_IDL_FILES ${SIGMAPLAN_IDL_FILES} PARENT_SCOPE)
set(SIGMAPLAN_IDL_ROOT ${SIGMAPLAN_IDL_ROOT} PARENT_SCOPE)
set(fastdds_srcs)
set(fastdds_stamps)
set(packages)
foreach(idl ${SIGMAPLAN_IDL_FILES})
  get_filename_component(dir ${idl} DIRECTORY)
  get_filename_component(dir ${dir} DIRECTORY)
  get_filename_component(pkg ${dir} NAME)
  list(APPEND packages ${pkg})
endforeach()
list(REMOVE_DUPLICATES packages)
foreach(pkg ${packages})
  file(GLOB pkg_idls CONFIGURE_DEPENDS ${SIGMAPLAN_IDL_ROOT}/${pkg}/msg/*.idl)
  set(outputs)
  foreach(idl ${pkg_idls})
    get_filename_component(stem ${idl} NAME_WE)
    foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
      list(APPEND outputs ${SIGMAPLAN_FASTDDS_OUT}/${pkg}/msg/${stem}${suffix})
    endforeach()
    list(APPEND fastdds_srcs ${SIGMAPLAN_FASTDDS_OUT}/${pkg}/msg/${stem}.cxx
                             ${SIGMAPLAN_FASTDDS_OUT}/${pkg}/msg/${stem}PubSubTypes.cxx)
  endforeach()
  # The stamp is the rule's output, the generated files its byproducts:
  # with the files as outputs, copy_if_different left them older than the
  # IDL and fastddsgen ran again on every build.
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_${pkg}.stamp)
  add_custom_command(
    OUTPUT ${stamp}
    BYPRODUCTS ${outputs}
    COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${SIGMAPLAN_FASTDDSGEN} -DIDL_ROOT=${SIGMAPLAN_IDL_ROOT}
            -DPKG=${pkg} -DOUT_ROOT=${SIGMAPLAN_FASTDDS_OUT}
            -DTMP=${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp/${pkg}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fastddsgen_package.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    # A package's types include other packages' IDL: depend on all of them.
    DEPENDS ${SIGMAPLAN_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/fastddsgen_package.cmake
    COMMENT "fastddsgen idl/dds/${pkg}"
    VERBATIM)
  list(APPEND fastdds_stamps ${stamp})
endforeach()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# Generated code: no project warnings / -Werror; SYSTEM include for users.
add_custom_target(sigmaplan_msgs_fastdds_gen DEPENDS ${fastdds_stamps})
add_library(sigmaplan_msgs_fastdds STATIC ${fastdds_srcs})
add_dependencies(sigmaplan_msgs_fastdds sigmaplan_msgs_fastdds_gen)
set_target_properties(sigmaplan_msgs_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sigmaplan_msgs_fastdds SYSTEM PUBLIC ${SIGMAPLAN_FASTDDS_OUT})
target_link_libraries(sigmaplan_msgs_fastdds PUBLIC fastrtps fastcdr)

# Cyclone DDS (C) type support from the same IDL, in cyclonedds/<pkg>/msg/.
# C++ includes "<pkg>/msg/<Type>.h" from that root, so the Cyclone and Fast
# DDS headers never meet in one translation unit.
if(SIGMAPLAN_WITH_CYCLONEDDS)
  sigmaplan_idlc_library(sigmaplan_msgs_cyclonedds ${SIGMAPLAN_IDL_ROOT}
                         ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds ${SIGMAPLAN_IDL_FILES})
endif()
