# The post stage: G*-code, travels, tilting-rotary table kinematics and machine G-code
# (algorithm library), its artefact I/O and the thin main.
add_library(isolayer_post STATIC gstar_code.cpp travel.cpp travel_search.cpp machine_gcode.cpp post_params.cpp printer_files.cpp)
target_include_directories(isolayer_post PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/stages/path)
target_link_libraries(isolayer_post PUBLIC isolayer_common isolayer_printed_part isolayer_viewer PRIVATE TBB::tbb)

add_library(isolayer_post_io STATIC post_io.cpp)
target_link_libraries(isolayer_post_io PUBLIC isolayer_post PRIVATE nlohmann_json::nlohmann_json)

# The executable reads path.h5 through the path stage's reader.
add_executable(isolayer-post main.cpp)
target_link_libraries(isolayer-post PRIVATE isolayer_post_io isolayer_path_io isolayer_slice_io nlohmann_json::nlohmann_json)
