# The contours stage: algorithm library (also called by slice), artefact I/O, thin main.
add_library(isolayer_contours STATIC iso_contour.cpp patches.cpp level_choice.cpp contours.cpp contours_params.cpp)
target_include_directories(isolayer_contours PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_contours PUBLIC isolayer_common)

add_library(isolayer_contours_io STATIC contours_io.cpp)
target_link_libraries(isolayer_contours_io PUBLIC isolayer_contours PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-contours main.cpp)
target_link_libraries(isolayer-contours PRIVATE isolayer_contours_io isolayer_field_io)
