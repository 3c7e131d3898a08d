find_package(GTest REQUIRED)
include(GoogleTest)

# shapeprint_test(NAME [LABEL [postgres]]): one GoogleTest binary, each test its own ctest entry.
# Labels: unit (default), data (reads the shared data), server (starts PostgreSQL), cli (runs the
# command line, which uses both cores: such tests reserve two processors so that `ctest -j2`
# does not oversubscribe), python (pytest). `ctest -L unit` runs the quick ones. `postgres`: the tests use the one
# server the postgres fixture below starts for the whole run.
set(SHAPEPRINT_TEST_POSTGRES_DIR ${CMAKE_BINARY_DIR}/test-postgres)
function(shapeprint_test name)
  set(label unit)
  if(ARGC GREATER 1)
    set(label ${ARGV1})
  endif()
  set(processors 1)
  if(label STREQUAL "cli")
    set(processors 2)
  endif()
  set(extra)
  if(ARGC GREATER 2 AND ARGV2 STREQUAL "postgres")
    set(extra FIXTURES_REQUIRED postgres
              ENVIRONMENT SHAPEPRINT_TEST_POSTGRES_DIR=${SHAPEPRINT_TEST_POSTGRES_DIR})
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shapeprint shapeprint_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS ${label} PROCESSORS ${processors} ${extra})
endfunction()

add_executable(postgres_fixture support/postgres_fixture.cpp)
target_link_libraries(postgres_fixture PRIVATE shapeprint_test_support)
add_test(NAME PostgresServer.Start
         COMMAND postgres_fixture start ${SHAPEPRINT_TEST_POSTGRES_DIR})
add_test(NAME PostgresServer.Stop COMMAND postgres_fixture stop ${SHAPEPRINT_TEST_POSTGRES_DIR})
set_tests_properties(PostgresServer.Start PROPERTIES FIXTURES_SETUP postgres LABELS server)
set_tests_properties(PostgresServer.Stop PROPERTIES FIXTURES_CLEANUP postgres LABELS server)

shapeprint_test(test_parallel)
shapeprint_test(test_error)
target_link_libraries(test_error PRIVATE shapeprint_store)
shapeprint_test(test_fingerprint_batch data)
target_link_libraries(test_fingerprint_batch PRIVATE shapeprint_applications)
shapeprint_test(test_compare_matrix data)
target_link_libraries(test_compare_matrix PRIVATE shapeprint_applications)
shapeprint_test(test_check_overlap data)
target_link_libraries(test_check_overlap PRIVATE shapeprint_applications)
shapeprint_test(test_find_duplicates data)
target_link_libraries(test_find_duplicates PRIVATE shapeprint_applications)
shapeprint_test(test_shape_store data)
target_link_libraries(test_shape_store PRIVATE shapeprint_applications)
shapeprint_test(test_rabin_hash)
shapeprint_test(test_minhash)
shapeprint_test(test_point_grid)
shapeprint_test(test_points_near)
shapeprint_test(test_read_surface data)
shapeprint_test(test_read_gltf)
shapeprint_test(test_read_3mf)
target_compile_definitions(test_read_3mf PRIVATE SHAPEPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(test_read_gltf PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_read_gltf shapeprint_cli)
shapeprint_test(test_fingerprint_file)
shapeprint_test(test_compact_fingerprint data)
shapeprint_test(test_sampling data)
shapeprint_test(test_shingle data)
shapeprint_test(test_spin_image data)
shapeprint_test(test_surface_measure data)
shapeprint_test(test_signature_code)
shapeprint_test(test_statistics)
shapeprint_test(test_format)
shapeprint_test(test_authenticate data)
target_link_libraries(test_authenticate PRIVATE shapeprint_applications)
shapeprint_test(test_plot)
target_link_libraries(test_plot PRIVATE shapeprint_plot PkgConfig::CAIRO)
shapeprint_test(test_read_scan_poses data)
shapeprint_test(test_read_labels data)
shapeprint_test(test_virtual_scanner data)
shapeprint_test(test_verify_overlap data)
shapeprint_test(test_resemblance_real data)
shapeprint_test(test_cli cli)
target_compile_definitions(test_cli PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_cli shapeprint_cli)
shapeprint_test(test_cli_arguments cli)
target_compile_definitions(test_cli_arguments PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_cli_arguments shapeprint_cli)
shapeprint_test(test_store server postgres)
shapeprint_test(test_retrieval)
shapeprint_test(test_query_store)
target_link_libraries(test_query_store PRIVATE shapeprint_store)
shapeprint_test(test_resource_limits data)
target_link_libraries(test_store PRIVATE shapeprint_store SQLite::SQLite3 PostgreSQL::PostgreSQL)
shapeprint_test(test_store_faults cli postgres)
target_link_libraries(test_store_faults PRIVATE shapeprint_store SQLite::SQLite3 PostgreSQL::PostgreSQL)
target_compile_definitions(test_store_faults PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_store_faults shapeprint_cli)
shapeprint_test(test_db_cli cli postgres)
target_compile_definitions(test_db_cli PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_db_cli shapeprint_cli)
shapeprint_test(test_overlap_hints data)
shapeprint_test(test_register_pair data)
shapeprint_test(test_align_scans data)
shapeprint_test(test_refine_poses data)
shapeprint_test(test_surface_agreement data)
shapeprint_test(test_http_server data)
target_link_libraries(test_http_server PRIVATE shapeprint_server shapeprint_applications
                      PkgConfig::HTTPLIB)

# The web page in Debian's chromium (playwright-core from web/node_modules), against `serve` on
# loopback; its screenshot is build/test-browser/serve-page.png.
add_test(NAME Browser.ThePageSearchesShowsInThreeDMapsAndListsDuplicatesInChromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run-browser-tests.sh
                 $<TARGET_FILE:shapeprint_cli> ${PROJECT_SOURCE_DIR} ${SHAPEPRINT_DATA_DIR}
                 ${CMAKE_BINARY_DIR}/test-browser/serve-page.png)
set_tests_properties(Browser.ThePageSearchesShowsInThreeDMapsAndListsDuplicatesInChromium
                     PROPERTIES LABELS browser PROCESSORS 2 TIMEOUT 600 SKIP_RETURN_CODE 77)

shapeprint_test(test_alignment_cli cli)
target_compile_definitions(test_alignment_cli PRIVATE SHAPEPRINT_CLI="$<TARGET_FILE:shapeprint_cli>")
add_dependencies(test_alignment_cli shapeprint_cli)

# find_package(shapeprint) from another project, against `cmake --install` of this build.
add_test(NAME Package.AConsumerProjectBuildsAgainstTheInstalledPackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check-consumer.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/off/tetrahedron.off)
set_tests_properties(Package.AConsumerProjectBuildsAgainstTheInstalledPackage
                     PROPERTIES LABELS cli PROCESSORS 2 TIMEOUT 600)

# The Debian package: its files and dependencies, and the CLI and Python module unpacked from it.
if(SHAPEPRINT_BUILD_PYTHON)
  add_test(NAME Package.TheDebianPackageHoldsEverythingAndRunsWhereUnpacked
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check-deb.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Package.TheDebianPackageHoldsEverythingAndRunsWhereUnpacked
                       PROPERTIES LABELS cli PROCESSORS 2 TIMEOUT 600)
endif()

# A multi-host run on this machine (network namespaces; docs/distributed.md): skipped with the
# reason when namespaces cannot be made, except under CI=true as root.
add_test(NAME Cluster.AWorkerHostLostMidRunLeavesEveryFileStoredOnce
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-cluster.sh $<TARGET_FILE:shapeprint_cli>
                 ${CMAKE_BINARY_DIR}/python ${SHAPEPRINT_DATA_DIR})
set_tests_properties(Cluster.AWorkerHostLostMidRunLeavesEveryFileStoredOnce PROPERTIES
  LABELS cluster PROCESSORS 2 TIMEOUT 300 SKIP_RETURN_CODE 77)

# The Python package against the library and the CLI (python/tests, pytest).
if(SHAPEPRINT_BUILD_PYTHON)
  add_test(NAME Python.Tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.Tests PROPERTIES LABELS python PROCESSORS 2 TIMEOUT 600
    FIXTURES_REQUIRED postgres
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SHAPEPRINT_CLI=$<TARGET_FILE:shapeprint_cli>;SHAPEPRINT_DEFAULT_DATA=${SHAPEPRINT_DATA_DIR};SHAPEPRINT_TEST_POSTGRES_DIR=${SHAPEPRINT_TEST_POSTGRES_DIR}")
endif()

# The layering of docs/architecture.md: no layer includes a later one.
add_test(NAME Layers.EachIncludesOnlyLowerLayers
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh)
set_tests_properties(Layers.EachIncludesOnlyLowerLayers PROPERTIES LABELS unit)
