cmake_minimum_required(VERSION 3.22)
project(shapeprint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Warnings on every target: the libraries, the CLI, tests, benchmarks and harnesses.
add_compile_options(-Wall -Wextra)

# libFuzzer harnesses (test/fuzz, scripts/run-fuzz.sh): everything instrumented for coverage,
# with AddressSanitizer and UndefinedBehaviorSanitizer. Needs clang.
option(SHAPEPRINT_FUZZ "Build the libFuzzer harnesses with clang instead of the test replays" OFF)
if(SHAPEPRINT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Open3D REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenMP REQUIRED)  # only to run Open3D's registration on one thread
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# lib3mf's pkg-config file asks for libzip and zlib too, which only its static build needs.
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
find_library(LIB3MF_LIBRARY 3MF REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)

# The layers, in data-flow order (docs/architecture.md). The core links only geometry and
# threading libraries; the store (SQLite, libpq) and the plots (Cairo) are separate targets.
add_library(shapeprint
  src/util/error.cpp
  src/util/progress.cpp
  src/util/invariant_random.cpp
  src/util/statistics.cpp
  src/util/format.cpp
  src/util/atomic_file.cpp
  src/io/read_surface.cpp
  src/io/read_obj.cpp
  src/io/read_off.cpp
  src/io/read_pcd.cpp
  src/io/read_ply.cpp
  src/io/read_stl.cpp
  src/io/read_gltf.cpp
  src/io/read_3mf.cpp
  src/io/text_lines.cpp
  src/io/write_surface.cpp
  src/io/read_scan_poses.cpp
  src/io/read_labels.cpp
  src/geometry/principal_axes.cpp
  src/geometry/surface.cpp
  src/geometry/point_grid.cpp
  src/geometry/points_near.cpp
  src/geometry/surface_measure.cpp
  src/geometry/project_to_surface.cpp
  src/geometry/normalize.cpp
  src/geometry/separate_pieces.cpp
  src/sampling/sample_surface.cpp
  src/shingles/shingle.cpp
  src/signatures/spin_image.cpp
  src/signatures/signature_code.cpp
  src/hashing/gf2_polynomial.cpp
  src/hashing/rabin_hash.cpp
  src/fingerprint/minhash.cpp
  src/fingerprint/resemblance.cpp
  src/fingerprint/fingerprint.cpp
  src/fingerprint/fingerprint_file.cpp
  src/fingerprint/compact_fingerprint.cpp
  src/pipeline/parameters.cpp
  src/pipeline/fingerprint_shape.cpp
  src/pipeline/resource_limits.cpp
  src/alignment/free_space.cpp
  src/alignment/fit_matched_motion.cpp
  src/alignment/overlap_hints.cpp
  src/alignment/verify_overlap.cpp
  src/alignment/register_pair.cpp
  src/alignment/align_scans.cpp
  src/alignment/refine_poses.cpp
  src/alignment/aligned_overlaps.cpp
  src/alignment/surface_agreement.cpp
  src/retrieval/lsh_bands.cpp
  src/retrieval/packed_fingerprints.cpp
  src/retrieval/lsh_index.cpp
  src/retrieval/lsh_self_join.cpp
  src/retrieval/classical_mds.cpp
  src/retrieval/retrieval_scores.cpp
)
# The spin-image kernel vectorises only when the compiler may evaluate both arms of a select and
# need not set errno for sqrt; neither changes a rounded result.
set_source_files_properties(src/signatures/spin_image.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/include/shapeprint/version.h @ONLY)
target_include_directories(shapeprint PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(shapeprint PRIVATE ${LIB3MF_INCLUDE_DIR})
target_link_libraries(shapeprint PUBLIC Eigen3::Eigen Open3D::Open3D TBB::tbb nlohmann_json::nlohmann_json
                      PRIVATE OpenMP::OpenMP_CXX TinyGLTF::TinyGLTF ${LIB3MF_LIBRARY})

add_library(shapeprint_store
  src/store/fingerprint_store.cpp
  src/store/fingerprint_for_store.cpp
  src/store/store_rows.cpp
  src/store/sqlite_store.cpp
  src/store/postgres_store.cpp
  src/store/query_store.cpp
  src/store/upgrade_store.cpp
)
target_link_libraries(shapeprint_store PUBLIC shapeprint PRIVATE SQLite::SQLite3 PostgreSQL::PostgreSQL)

# The workflow floor: what the command line, the Python module and any other front end do,
# one function per header (docs/architecture.md).
add_library(shapeprint_applications
  src/applications/fingerprint_batch.cpp
  src/applications/authenticate.cpp
  src/applications/check_overlap.cpp
  src/applications/compare_matrix.cpp
  src/applications/find_duplicates.cpp
  src/applications/fit_fragments.cpp
  src/applications/align_scan_set.cpp
  src/applications/shape_store.cpp
  src/applications/motion_json.cpp
  src/applications/shape_space.cpp
  src/applications/evaluate_collection.cpp
)
target_link_libraries(shapeprint_applications PUBLIC shapeprint shapeprint_store)

add_library(shapeprint_plot
  src/plot/heatmap.cpp
  src/plot/line_plot.cpp
  src/plot/palette.cpp
  src/plot/png_canvas.cpp
  src/plot/scatter_plot.cpp
  src/plot/contact_sheet.cpp
  src/plot/shape_view.cpp
  src/plot/thumbnail.cpp
  src/plot/point_render.cpp
)
target_link_libraries(shapeprint_plot PUBLIC shapeprint PRIVATE PkgConfig::CAIRO)

# `serve`: the workflow floor over HTTP (cpp-httplib), and the web page it serves
# (web/, with three.js from npm: scripts/install-deps.sh), copied to share/shapeprint/web.
add_library(shapeprint_server
  src/server/shape_service.cpp
  src/server/http_server.cpp
)
target_link_libraries(shapeprint_server PUBLIC shapeprint_applications
                      PRIVATE shapeprint_plot PkgConfig::HTTPLIB)
include(cmake/web_page.cmake)

# Position-independent, so that the Python extension module can link them.
set_target_properties(shapeprint shapeprint_store shapeprint_applications shapeprint_plot
                      shapeprint_server PROPERTIES POSITION_INDEPENDENT_CODE ON)

# As other projects see them (find_package(shapeprint), docs/packaging.md).
add_library(shapeprint::shapeprint ALIAS shapeprint)
add_library(shapeprint::store ALIAS shapeprint_store)
add_library(shapeprint::plot ALIAS shapeprint_plot)
add_library(shapeprint::applications ALIAS shapeprint_applications)
add_library(shapeprint::server ALIAS shapeprint_server)
set_target_properties(shapeprint_store PROPERTIES EXPORT_NAME store)
set_target_properties(shapeprint_applications PROPERTIES EXPORT_NAME applications)
set_target_properties(shapeprint_plot PROPERTIES EXPORT_NAME plot)
set_target_properties(shapeprint_server PROPERTIES EXPORT_NAME server)

add_executable(shapeprint_cli
  apps/shapeprint/main.cpp
  apps/shapeprint/shared_options.cpp
  apps/shapeprint/fingerprint_command.cpp
  apps/shapeprint/compare_command.cpp
  apps/shapeprint/exact_command.cpp
  apps/shapeprint/matrix_command.cpp
  apps/shapeprint/info_command.cpp
  apps/shapeprint/verify_command.cpp
  apps/shapeprint/db_command.cpp
  apps/shapeprint/db_shared.cpp
  apps/shapeprint/db_init_command.cpp
  apps/shapeprint/db_add_command.cpp
  apps/shapeprint/db_query_command.cpp
  apps/shapeprint/db_manage_command.cpp
  apps/shapeprint/db_upgrade_command.cpp
  apps/shapeprint/embed_command.cpp
  apps/shapeprint/evaluate_command.cpp
  apps/shapeprint/overlap_command.cpp
  apps/shapeprint/align_command.cpp
  apps/shapeprint/duplicates_command.cpp
  apps/shapeprint/fragments_command.cpp
  apps/shapeprint/serve_command.cpp
)
set_target_properties(shapeprint_cli PROPERTIES OUTPUT_NAME shapeprint)
target_link_libraries(shapeprint_cli PRIVATE shapeprint_applications shapeprint_plot
                      shapeprint_server CLI11::CLI11)
add_dependencies(shapeprint_cli shapeprint_web_page)

install(TARGETS shapeprint shapeprint_store shapeprint_applications shapeprint_plot
        shapeprint_server EXPORT shapeprintTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS shapeprint_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/shapeprint ${PROJECT_BINARY_DIR}/generated/include/shapeprint
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SHAPEPRINT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/shapeprint)
install(EXPORT shapeprintTargets NAMESPACE shapeprint:: DESTINATION ${SHAPEPRINT_CMAKE_DIR})
configure_package_config_file(cmake/shapeprintConfig.cmake.in
  ${PROJECT_BINARY_DIR}/shapeprintConfig.cmake INSTALL_DESTINATION ${SHAPEPRINT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shapeprintConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shapeprintConfig.cmake
        ${PROJECT_BINARY_DIR}/shapeprintConfigVersion.cmake DESTINATION ${SHAPEPRINT_CMAKE_DIR})

# The Python package (python/), when pybind11 is installed (scripts/install-deps.sh installs it).
# It is built for the system's Python (Debian's numpy, pytest and Dask are installed for it),
# not for whatever `python3` comes first on the PATH.
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
option(SHAPEPRINT_BUILD_PYTHON "Build the Python package" ${pybind11_FOUND})
if(SHAPEPRINT_BUILD_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

# Helpers for tests and benchmarks (shared data location, shape perturbations).
set(SHAPEPRINT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "folder of the shared real data")
add_library(shapeprint_test_support STATIC test/support/test_support.cpp
            test/support/virtual_scanner.cpp
            test/support/postgres_server.cpp
            test/support/version_1_store.cpp)
target_include_directories(shapeprint_test_support PUBLIC test/support)
target_link_libraries(shapeprint_test_support PUBLIC shapeprint shapeprint_store
                      PRIVATE PostgreSQL::PostgreSQL SQLite::SQLite3)
target_compile_definitions(shapeprint_test_support PRIVATE
                           SHAPEPRINT_DEFAULT_DATA_DIR="${SHAPEPRINT_DATA_DIR}")

option(SHAPEPRINT_BUILD_TESTS "Build the GoogleTest suite" ON)
if(SHAPEPRINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(SHAPEPRINT_BUILD_TESTS OR SHAPEPRINT_FUZZ)
  add_subdirectory(test/fuzz)
endif()

option(SHAPEPRINT_BUILD_BENCH "Build the benchmarks" ON)
if(SHAPEPRINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# A Debian package of the CLI, the libraries, the headers, the CMake package and the Python
# module: `cpack -G DEB` in the build folder (scripts/build-deb.sh). Shared-library dependencies
# come from dpkg-shlibdeps; the rest are what the headers and the Python module need.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shapeprint)
set(CPACK_PACKAGE_VENDOR "shapeprint developers")
set(CPACK_PACKAGE_CONTACT "shapeprint developers <shapeprint@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "probabilistic fingerprints of 3D shapes: CLI, C++ library, Python module")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libopen3d-dev, libtbb-dev, nlohmann-json3-dev, libtinygltf-dev, lib3mf-dev, libsqlite3-dev, libpq-dev, libcairo2-dev, libcpp-httplib-dev, python3, python3-numpy")
include(CPack)
