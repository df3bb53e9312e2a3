# C++ code generated from the .proto files at build time (nothing generated is
# committed). Import paths are relative to the repository root, so a proto
# imports "idl/config/scenario.proto" and C++ includes
# "idl/config/scenario.pb.h".

get_filename_component(SIGMAPLAN_PROTO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(SIGMAPLAN_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(SIGMAPLAN_PROTOS
  config/scenario.proto
  config/recording.proto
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
