# fourpop::client: the CLI as a testable library (one file per subcommand) behind a small main.
# It links fourpop::server only for the proto <-> domain mapping (server/src/grpc/convert.hpp)
# that `fourpop run` shares with the daemon.
file(GLOB_RECURSE FOURPOP_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM FOURPOP_CLIENT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(fourpop_client STATIC ${FOURPOP_CLIENT_SOURCES})
add_library(fourpop::client ALIAS fourpop_client)
target_include_directories(fourpop_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fourpop_client
  PUBLIC fourpop::core fourpop::server fourpop::proto gRPC::grpc++ CLI11::CLI11 spdlog::spdlog
  PRIVATE fourpop_warnings)

add_executable(fourpop src/main.cpp)
target_link_libraries(fourpop PRIVATE fourpop::client fourpop_warnings)
