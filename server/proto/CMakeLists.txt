# grpc.reflection.v1alpha, served by fourpopd itself so the bearer token guards it
# (server/src/grpc/reflection_service.hpp): generated code in its own library like fourpop_proto.
# gRPC's own reflection library must not be linked beside it (one proto registered twice aborts).
add_library(fourpop_reflection_proto STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/grpc/reflection/v1alpha/reflection.proto)
target_link_libraries(fourpop_reflection_proto
  PUBLIC protobuf::libprotobuf gRPC::grpc++ fourpop_sanitizers)
target_include_directories(fourpop_reflection_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fourpop_reflection_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fourpop_reflection_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
