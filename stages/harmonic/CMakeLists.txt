# The harmonic stage: algorithm library (also called by slice), artefact I/O, thin main.
add_library(isolayer_harmonic STATIC harmonic.cpp clip_to_solid.cpp harmonic_params.cpp)
target_include_directories(isolayer_harmonic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_harmonic PUBLIC isolayer_common isolayer_fill PRIVATE isolayer_meshio TBB::tbb)

# harmonic.h5 (artefact `layers`: harmonic_io.h's Layer, a value type).
add_library(isolayer_harmonic_io STATIC harmonic_io.cpp)
target_include_directories(isolayer_harmonic_io PUBLIC ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(isolayer_harmonic_io PUBLIC isolayer_common PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-harmonic main.cpp)
target_link_libraries(isolayer-harmonic PRIVATE isolayer_harmonic_io isolayer_harmonic isolayer_fill_io isolayer_field_io TBB::tbb)
