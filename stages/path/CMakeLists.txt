# The path stage (Section 3): algorithm library, artefact I/O, thin main.
add_library(isolayer_path STATIC path_params.cpp rings.cpp ring_coverage.cpp ring_order.cpp orientation.cpp head_clearance.cpp printed_beads.cpp clear_axes.cpp path.cpp)
target_include_directories(isolayer_path PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_path PUBLIC isolayer_common isolayer_toolpath isolayer_surface_trees isolayer_contours)

# The toolpath (toolpath.h: a value type, no algorithm), for the path stage, its artefact and post.
add_library(isolayer_toolpath INTERFACE)
target_include_directories(isolayer_toolpath INTERFACE ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(isolayer_toolpath INTERFACE Eigen3::Eigen)

# path.h5 (toolpath.h), for the path stage and post.
add_library(isolayer_path_io STATIC path_io.cpp)
target_link_libraries(isolayer_path_io PUBLIC isolayer_common isolayer_toolpath)

add_executable(isolayer-path main.cpp)
target_link_libraries(isolayer-path PRIVATE isolayer_path_io isolayer_path isolayer_slice_io nlohmann_json::nlohmann_json)
