# The fill stage: algorithm library (also called by slice), artefact I/O, thin main.
add_library(isolayer_fill STATIC spline.cpp flatten.cpp advancing_front.cpp delaunay_flips.cpp delaunay_refinement.cpp fill.cpp fill_params.cpp)
target_include_directories(isolayer_fill PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_fill PUBLIC isolayer_common PRIVATE CGAL::CGAL)

add_library(isolayer_fill_io STATIC fill_io.cpp)
target_link_libraries(isolayer_fill_io PUBLIC isolayer_fill PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-fill main.cpp)
target_link_libraries(isolayer-fill PRIVATE isolayer_fill_io isolayer_contours_io TBB::tbb)
