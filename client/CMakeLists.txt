# fourpop::client: the CLI as a testable library (one file per subcommand) behind a small main.
# It shares the v1 API, the proto <-> domain mapping and the spec-file format with the daemon
# through fourpop::api, and links nothing of the server (no SQLite, job queue or reflection).
file(GLOB_RECURSE FOURPOP_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM FOURPOP_CLIENT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(fourpop_client STATIC ${FOURPOP_CLIENT_SOURCES})
add_library(fourpop::client ALIAS fourpop_client)
target_include_directories(fourpop_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fourpop_client
  PUBLIC fourpop::api fourpop::core gRPC::grpc++ CLI11::CLI11 spdlog::spdlog
  PRIVATE fourpop_warnings PkgConfig::CAIRO)

add_executable(fourpop src/main.cpp)
target_link_libraries(fourpop PRIVATE fourpop::client fourpop_warnings)
