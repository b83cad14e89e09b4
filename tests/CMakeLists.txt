include(GoogleTest)

# Every tests/<label>/*_test.cpp is one executable whose tests carry the directory's ctest label.
# The file name's prefix picks what it links: server_* the server library, client_* the CLI
# library, proto_* the generated API, anything else the physics core alone (so the core's tests
# never wait for gRPC code).
function(fourpop_add_test_dir label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*_test.cpp)
  foreach(source IN LISTS sources)
    get_filename_component(name ${source} NAME_WE)
    set(target ${label}_${name})
    add_executable(${target} ${source})
    if(name MATCHES "^server_")
      target_link_libraries(${target} PRIVATE fourpop::server)
    elseif(name MATCHES "^client_")
      target_link_libraries(${target} PRIVATE fourpop::client fourpop::server)
    elseif(name MATCHES "^proto_")
      target_link_libraries(${target} PRIVATE fourpop::proto)
    else()
      target_link_libraries(${target} PRIVATE fourpop::core)
    endif()
    target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock fourpop_warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      FOURPOP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      FOURPOP_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    if(name MATCHES "fuzz")
      target_compile_definitions(${target} PRIVATE
        FOURPOP_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
    endif()
    gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

foreach(label unit physics integration regression validation)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${label})
    fourpop_add_test_dir(${label})
  endif()
endforeach()

if(FOURPOP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*.cpp)
  if(bench_sources)
    add_executable(fourpop-bench ${bench_sources})
    target_link_libraries(fourpop-bench PRIVATE fourpop::core benchmark::benchmark fourpop_warnings)
  endif()
endif()
