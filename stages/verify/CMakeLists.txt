# The verification stage: the plan judged from its G*-code and the part's mesh (algorithm
# library: bead sampling, the voxel grid and its cone queries, the checks; artefact I/O; thin main).
add_library(isolayer_verify STATIC bead_samples.cpp voxel_grid.cpp convex_intersection.cpp bead_support.cpp solid_columns.cpp verify.cpp verify_params.cpp)
target_include_directories(isolayer_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The G*-code's parser and the machine file's joints from post's isolayer_gcode (not its travel
# planning), the exact nearest-triangle trees from common/printed_part.
target_link_libraries(isolayer_verify PUBLIC isolayer_common isolayer_gcode isolayer_surface_trees PRIVATE TBB::tbb)

add_library(isolayer_verify_io STATIC verify_io.cpp)
# verify.h5, and the verdict put into the toolpath viewer beside print.gcode.
target_link_libraries(isolayer_verify_io PUBLIC isolayer_verify nlohmann_json::nlohmann_json PRIVATE isolayer_viewer)

add_executable(isolayer-verify main.cpp)
target_link_libraries(isolayer-verify PRIVATE isolayer_verify_io isolayer_field_io)
