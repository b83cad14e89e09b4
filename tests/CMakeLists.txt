include(GoogleTest)

# What each test executable links, declared per file (tests/<label>/<name>.cpp): the physics
# core alone unless listed here, so the core's tests never wait for gRPC code. A test that uses a
# library directly (Eigen, gRPC) declares it, rather than relying on the core's private links.
# The CLI's tests link fourpop::client (and so fourpop::api), not the server: only a test that
# runs daemon code in-process links fourpop::server (the fuzz properties query a real
# catalogue; the outcome column test checks the catalogue and the CSV export against one table).
set(fourpop_test_links_api unit/api_convert_test unit/api_bearer_token_test unit/api_predict_test
  integration/server_deploy_test)
set(fourpop_test_links_server
  integration/server_api_test integration/server_daemon_process_test
  integration/server_hardening_test
  unit/client_fuzz_properties_test
  unit/server_catalogue_test unit/server_catalogue_lock_test unit/server_job_progress_test
  unit/server_listen_address_test unit/server_outcome_columns_test
  unit/server_job_service_test unit/server_job_checkpoint_test unit/server_spec_json_test
  unit/server_slurm_test slurm/slurm_executor_test)
set(fourpop_test_links_client
  integration/client_cli_test integration/client_daemon_test integration/client_tls_test
  unit/client_format_test unit/client_fuzz_properties_test unit/client_input_hardening_test
  unit/client_options_test unit/client_report_test unit/server_outcome_columns_test)
set(fourpop_test_links_eigen unit/sph_jaumann_rotation_test)
# Tests of the run loop's owners include their private headers, "run/...", from core/src.
set(fourpop_test_includes_core_src unit/run_progress_reporter_test unit/run_restitution_sampler_test)
# The report's test reads its PNG figures back with Cairo.
set(fourpop_test_links_cairo unit/client_report_test)

# fourpop::test_support: what the tests share, included as "support/...": temporary directories,
# processes (free ports, commands run through the shell or exec'd, a background daemon always
# stopped), the brute-force neighbour search the cell list is checked against, the brute-force
# SPH right-hand sides the integrator's pair pass is checked against (the same pair terms,
# fourpop/sph/pair_terms.hpp), the keys of an outcome's JSON, and tiny specs and stand-in
# outcomes. Header-only; every test links it.
add_library(fourpop_test_support INTERFACE)
add_library(fourpop::test_support ALIAS fourpop_test_support)
target_sources(fourpop_test_support INTERFACE
  FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  FILES support/temp_dir.hpp support/process.hpp support/brute_force_neighbours.hpp
        support/reference_sph_rates.hpp support/outcome_json.hpp support/fixtures.hpp)
target_link_libraries(fourpop_test_support INTERFACE fourpop::core Threads::Threads)

# Every tests/<label>/*_test.cpp is one executable whose tests carry the directory's ctest label.
function(fourpop_add_test_dir label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*_test.cpp)
  foreach(source IN LISTS sources)
    get_filename_component(name ${source} NAME_WE)
    set(target ${label}_${name})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE fourpop::core)
    if("${label}/${name}" IN_LIST fourpop_test_links_api)
      target_link_libraries(${target} PRIVATE fourpop::api)
    endif()
    if("${label}/${name}" IN_LIST fourpop_test_links_server)
      target_link_libraries(${target} PRIVATE fourpop::server)
    endif()
    if("${label}/${name}" IN_LIST fourpop_test_links_client)
      target_link_libraries(${target} PRIVATE fourpop::client)
    endif()
    if("${label}/${name}" IN_LIST fourpop_test_links_eigen)
      target_link_libraries(${target} PRIVATE Eigen3::Eigen)
    endif()
    if("${label}/${name}" IN_LIST fourpop_test_includes_core_src)
      target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
    endif()
    if("${label}/${name}" IN_LIST fourpop_test_links_cairo)
      target_link_libraries(${target} PRIVATE PkgConfig::CAIRO)
    endif()
    target_link_libraries(${target} PRIVATE fourpop::test_support GTest::gtest GTest::gtest_main
                          GTest::gmock fourpop_warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      FOURPOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FOURPOP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      FOURPOP_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    if(name MATCHES "fuzz")
      target_compile_definitions(${target} PRIVATE
        FOURPOP_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
    endif()
    if(label STREQUAL "slurm")
      # Each starts a Slurm cluster of its own on this machine: one at a time, so two never
      # share the two CPUs of the test node (scripts/slurm-test-cluster.sh).
      gtest_discover_tests(${target} PROPERTIES LABELS ${label} RESOURCE_LOCK slurm_cluster
                           DISCOVERY_TIMEOUT 60)
    else()
      gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
endfunction()

foreach(label unit physics integration regression validation slurm)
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
