# libFuzzer targets (configure with -DISOLAYER_FUZZ=ON and clang; tools/fuzz builds and runs
# them): the mesh readers, the pipeline-file and parameter parser, the artefact reader, the
# stage readers (fuzz_stage_readers: well-formed artefacts with inconsistent contents).
# The artefact seeds come from tests/support (the corruption tests use them too).
add_library(isolayer_artefact_seeds STATIC ${PROJECT_SOURCE_DIR}/tests/support/artefact_seeds.cpp)
target_include_directories(isolayer_artefact_seeds PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(isolayer_artefact_seeds PUBLIC isolayer_common)

function(isolayer_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

isolayer_fuzzer(fuzz_mesh_reader isolayer_meshio)
isolayer_fuzzer(fuzz_pipeline isolayer_common)
isolayer_fuzzer(fuzz_artefact_reader isolayer_artefact_seeds)
isolayer_fuzzer(fuzz_stage_readers isolayer_artefact_seeds isolayer_stage_readers)

add_executable(write_artefact_seeds write_artefact_seeds.cpp)
target_link_libraries(write_artefact_seeds PRIVATE isolayer_artefact_seeds)
set_target_properties(write_artefact_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
