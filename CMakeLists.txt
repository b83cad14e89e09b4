cmake_minimum_required(VERSION 3.25)
project(fourpop VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Options are for tests, OpenMP and sanitizers only: physics is chosen per job by spec fields.
option(FOURPOP_BUILD_TESTS "Build the test suite" ON)
option(FOURPOP_BUILD_BENCHMARKS "Build the Google Benchmark suite (fourpop-bench)" ON)
option(FOURPOP_WITH_OPENMP "Run the SPH loops with OpenMP threads" ON)
option(FOURPOP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)            # module mode: Debian ships no protobuf config
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# Cairo draws the report's figures (client/src/report/figure.cpp), its text through fontconfig
# and FreeType. Debian ships a pkg-config file for it, no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
if(FOURPOP_WITH_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# The code version goes into every outcome's provenance, so a catalogue row names the code that
# made it: written at build time by cmake/code_version.cmake (core/CMakeLists.txt).

# Warnings for project code only (generated protobuf code gets none of these).
add_library(fourpop_warnings INTERFACE)
target_compile_options(fourpop_warnings INTERFACE -Wall -Wextra -Werror)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O2
# (GCC bug 105329); they are not in project code, so they must not fail the build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fourpop_warnings INTERFACE -Wno-restrict)
endif()
# Sanitizers as a target of their own: the core links it PUBLIC, so every library, executable and
# test built on the core gets the flags (the generated protobuf code links it through
# fourpop_proto too), and nothing else in the build changes with the option.
add_library(fourpop_sanitizers INTERFACE)
if(FOURPOP_SANITIZE)
  target_compile_options(fourpop_sanitizers INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer)
  target_link_options(fourpop_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)

if(FOURPOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
