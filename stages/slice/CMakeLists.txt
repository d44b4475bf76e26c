# The slice stage: the decomposition (Section 2.3), its thickness queries on the printed part
# (common/printed_part), its artefact I/O and the thin main.
add_library(isolayer_slice_decomposition STATIC decomposition.cpp)
target_include_directories(isolayer_slice_decomposition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_slice_decomposition PUBLIC isolayer_printed_part isolayer_contours isolayer_fill isolayer_harmonic isolayer_field TBB::tbb)

add_library(isolayer_slice_io STATIC slice_io.cpp)
target_link_libraries(isolayer_slice_io PUBLIC isolayer_slice_decomposition PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-slice main.cpp)
target_link_libraries(isolayer-slice PRIVATE isolayer_slice_io isolayer_field_io)
