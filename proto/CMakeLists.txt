# fourpop::proto: generated protobuf + gRPC code of the versioned v1 API. Kept in its own library
# so it compiles once; no project warnings apply to generated code.
file(GLOB FOURPOP_PROTO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fourpop/v1/*.proto)
add_library(fourpop_proto STATIC ${FOURPOP_PROTO_FILES})
add_library(fourpop::proto ALIAS fourpop_proto)
target_link_libraries(fourpop_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ fourpop_sanitizers)
target_include_directories(fourpop_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fourpop_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fourpop_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
