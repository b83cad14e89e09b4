# fourpop::server: job model, queue, workers, catalogue (plain C++) and the thin gRPC adapter.
# The proto <-> domain mapping it shares with the CLI is fourpop::api (proto/).
add_subdirectory(proto)

file(GLOB_RECURSE FOURPOP_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM FOURPOP_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(fourpop_server STATIC ${FOURPOP_SERVER_SOURCES})
add_library(fourpop::server ALIAS fourpop_server)
target_include_directories(fourpop_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fourpop_server
  PUBLIC fourpop::api fourpop::core SQLite::SQLite3 spdlog::spdlog gRPC::grpc++
    fourpop_reflection_proto
  PRIVATE fourpop_warnings)

add_executable(fourpopd src/main.cpp)
target_link_libraries(fourpopd PRIVATE fourpop::server CLI11::CLI11 fourpop_warnings)
