add_executable(signature_defaults signature_defaults.cpp)
target_link_libraries(signature_defaults PRIVATE shapeprint shapeprint_test_support)
add_executable(table1 table1.cpp)
target_link_libraries(table1 PRIVATE shapeprint shapeprint_test_support CLI11::CLI11)
add_executable(accuracy accuracy.cpp)
target_link_libraries(accuracy PRIVATE shapeprint shapeprint_plot shapeprint_test_support CLI11::CLI11)
add_executable(signature_study signature_study.cpp)
target_link_libraries(signature_study PRIVATE shapeprint shapeprint_test_support CLI11::CLI11)
add_executable(retrieval retrieval.cpp)
target_link_libraries(retrieval PRIVATE shapeprint shapeprint_store shapeprint_test_support CLI11::CLI11
                      PostgreSQL::PostgreSQL SQLite::SQLite3)
add_executable(alignment alignment.cpp)
target_link_libraries(alignment PRIVATE shapeprint shapeprint_plot shapeprint_test_support CLI11::CLI11)
add_executable(alignment_testbed alignment_testbed.cpp)
target_link_libraries(alignment_testbed PRIVATE shapeprint_applications shapeprint_test_support
                      CLI11::CLI11)
target_compile_definitions(alignment_testbed PRIVATE SHAPEPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(invariance invariance.cpp)
target_link_libraries(invariance PRIVATE shapeprint_applications shapeprint_test_support CLI11::CLI11)
target_compile_definitions(invariance PRIVATE SHAPEPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The variant test bed of `duplicates`; sha256 (a peer: file hashes) from OpenSSL.
find_package(OpenSSL REQUIRED)
# Re-meshed variants by CGAL's isotropic remeshing (header-only; libcgal-dev comes with the
# libcgal-demo meshes).
find_package(CGAL REQUIRED)
add_executable(duplicates duplicates.cpp remeshed.cpp)
target_link_libraries(duplicates PRIVATE shapeprint_applications shapeprint_test_support
                      OpenSSL::Crypto CLI11::CLI11 CGAL::CGAL)
target_compile_definitions(duplicates PRIVATE SHAPEPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(store_size store_size.cpp)
target_link_libraries(store_size PRIVATE shapeprint_applications shapeprint_test_support CLI11::CLI11
                      SQLite::SQLite3 PostgreSQL::PostgreSQL)
add_executable(bbit bbit.cpp)
target_link_libraries(bbit PRIVATE shapeprint_applications shapeprint_test_support CLI11::CLI11)
add_executable(self_join self_join.cpp)
target_link_libraries(self_join PRIVATE shapeprint shapeprint_test_support CLI11::CLI11)
add_executable(scaling scaling.cpp)
target_link_libraries(scaling PRIVATE shapeprint shapeprint_plot shapeprint_test_support CLI11::CLI11)

# Peer benchmark against PCL's spin images: built only when PCL is installed
# (scripts/install-peers.sh); neither the library nor the tests need it.
# PCL's own CMake package drags in VTK (whose Debian config fails without MPI), so the headers
# and the four libraries the benchmark uses are looked up directly.
find_path(PCL_HEADERS pcl/features/spin_image.h PATH_SUFFIXES pcl-1.13 pcl-1.12)
find_library(PCL_FEATURES pcl_features)
find_library(PCL_COMMON pcl_common)
find_library(PCL_SEARCH pcl_search)
find_library(PCL_KDTREE pcl_kdtree)
if(PCL_HEADERS AND PCL_FEATURES AND PCL_COMMON AND PCL_SEARCH AND PCL_KDTREE)
  add_executable(spin_image_peer spin_image_peer.cpp)
  target_include_directories(spin_image_peer SYSTEM PRIVATE ${PCL_HEADERS})
  target_link_libraries(spin_image_peer PRIVATE shapeprint shapeprint_test_support CLI11::CLI11
                        ${PCL_FEATURES} ${PCL_SEARCH} ${PCL_KDTREE} ${PCL_COMMON})
endif()
add_executable(overlap overlap.cpp)
target_link_libraries(overlap PRIVATE shapeprint shapeprint_plot shapeprint_test_support CLI11::CLI11)

# Micro-benchmarks of what a query repeats (Google Benchmark, Debian libbenchmark-dev).
find_package(benchmark REQUIRED)
add_executable(micro micro.cpp)
target_link_libraries(micro PRIVATE shapeprint benchmark::benchmark)
add_executable(serve_load serve_load.cpp)
target_link_libraries(serve_load PRIVATE shapeprint_server shapeprint_test_support CLI11::CLI11
                      PkgConfig::HTTPLIB)
