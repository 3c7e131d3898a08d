# Fuzz harnesses (docs/reliability.md). With SHAPEPRINT_FUZZ (clang, scripts/run-fuzz.sh) each is
# a libFuzzer binary; otherwise each is linked with replay_main.cpp and its corpus folder becomes
# a test, so every input ever committed keeps being read.
set(SHAPEPRINT_FUZZ_FORMATS fp off ply obj stl gltf glb 3mf xyz pcd conf labels)
foreach(format ${SHAPEPRINT_FUZZ_FORMATS})
  set(target fuzz_${format})
  if(SHAPEPRINT_FUZZ)
    add_executable(${target} fuzz_reader.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} fuzz_reader.cpp replay_main.cpp)
    add_test(NAME Fuzz.Replay.${format}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${format})
    set_tests_properties(Fuzz.Replay.${format} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
  target_compile_definitions(${target} PRIVATE SHAPEPRINT_FUZZ_FORMAT="${format}")
  target_link_libraries(${target} PRIVATE shapeprint)
endforeach()
