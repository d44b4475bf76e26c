# The slice stage: the printed part as a narrow-band distance grid (OpenVDB), for the
# thickness queries of Section 2.3, and the volume field on a grid of the part's interior.
# OpenVDB stays private: its headers are only seen by printed_part.cpp and volume_field.cpp.
find_package(OpenVDB REQUIRED)

add_library(isolayer_slice STATIC printed_part.cpp surface_trees.cpp volume_field.cpp)
target_include_directories(isolayer_slice PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_slice PUBLIC isolayer_common PRIVATE OpenVDB::openvdb)

# The decomposition (Section 2.3), its artefact I/O and the thin main.
# The volume field's layers (volume_layers.cpp) remesh through CGAL.
add_library(isolayer_slice_decomposition STATIC decomposition.cpp volume_layers.cpp)
target_link_libraries(isolayer_slice_decomposition PUBLIC isolayer_slice isolayer_contours isolayer_fill isolayer_harmonic isolayer_field TBB::tbb
                      PRIVATE isolayer_meshio)

add_library(isolayer_slice_io STATIC slice_io.cpp)
target_link_libraries(isolayer_slice_io PUBLIC isolayer_slice_decomposition PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-slice main.cpp)
target_link_libraries(isolayer-slice PRIVATE isolayer_slice_io isolayer_field_io)
