# fourpop::core: physics and analysis. No gRPC, protobuf or SQLite dependency (docs/design.md §2).
file(GLOB_RECURSE FOURPOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# version.cpp names the code (git describe --dirty) at every build, not at configure time.
set(FOURPOP_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(fourpop_code_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in -DOUT=${FOURPOP_VERSION_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/code_version.cmake
  BYPRODUCTS ${FOURPOP_VERSION_CPP}
  COMMENT "Code version (git describe --dirty)")
add_library(fourpop_core STATIC ${FOURPOP_CORE_SOURCES} ${FOURPOP_VERSION_CPP})
add_dependencies(fourpop_core fourpop_code_version)
add_library(fourpop::core ALIAS fourpop_core)
target_include_directories(fourpop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# No public header of the core includes Eigen, PNG, HDF5 or Cairo: they are the implementation's.
target_link_libraries(fourpop_core
  PUBLIC Threads::Threads fourpop_sanitizers
  PRIVATE fourpop_warnings Eigen3::Eigen PNG::PNG HDF5::HDF5 PkgConfig::CAIRO)
if(FOURPOP_WITH_OPENMP)
  target_link_libraries(fourpop_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# The hot loops are written to vectorise; let the compiler use the build machine's vector units
# only when asked (a catalogue built on one machine must run on another).
set(FOURPOP_TARGET_ARCH "" CACHE STRING
    "Instruction set for the core, passed as -march= (e.g. x86-64-v3 for AVX2 + FMA); empty = the compiler's default (x86-64, SSE2)")
if(FOURPOP_TARGET_ARCH)
  target_compile_options(fourpop_core PRIVATE -march=${FOURPOP_TARGET_ARCH})
endif()
# The pair loops (src/sph/solid_body_rates.cpp) are SIMD loops with selects: without errno from sqrt
# and with FP operations known not to trap, the compiler may evaluate both sides of a select
# and vectorise them. Neither flag changes a computed value (unlike -ffast-math).
set_source_files_properties(src/sph/solid_body_rates.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
