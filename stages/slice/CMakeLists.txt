# The slice stage: the decomposition (Section 2.3) with its thickness queries on the printed
# part (common/printed_part); the volume field on an OpenVDB grid of the part's interior
# (volume_field.cpp: OpenVDB stays private to it) and its layers (volume_layers.cpp, remeshed
# through CGAL); its artefact I/O and the thin main.
find_package(OpenVDB REQUIRED)

add_library(isolayer_volume_field STATIC volume_field.cpp)
target_include_directories(isolayer_volume_field PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_volume_field PUBLIC isolayer_common PRIVATE OpenVDB::openvdb)

add_library(isolayer_slice_decomposition STATIC decomposition.cpp decompose_volume.cpp flat_levels.cpp volume_layers.cpp slice_params.cpp)
target_include_directories(isolayer_slice_decomposition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_slice_decomposition PUBLIC isolayer_printed_part isolayer_volume_field isolayer_contours isolayer_fill
                      isolayer_harmonic isolayer_field TBB::tbb PRIVATE isolayer_meshio)

# slice.h5 (decomposition_result.h written, slice_layers.h read back): path and post read it
# without the decomposition behind it.
add_library(isolayer_slice_io STATIC slice_io.cpp)
target_include_directories(isolayer_slice_io PUBLIC ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(isolayer_slice_io PUBLIC isolayer_common PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-slice main.cpp)
target_link_libraries(isolayer-slice PRIVATE isolayer_slice_io isolayer_slice_decomposition isolayer_field_io)
