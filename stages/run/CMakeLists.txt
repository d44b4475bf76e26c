# The runner: `isolayer run`, `isolayer inspect`, `isolayer plots`, `isolayer view`.
add_library(isolayer_runner STATIC runner.cpp report.cpp child_process.cpp inspect.cpp plots.cpp)
target_include_directories(isolayer_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_runner PUBLIC isolayer_common nlohmann_json::nlohmann_json)
isolayer_embed_at_build(isolayer_runner isolayer::run plots_script ${PROJECT_SOURCE_DIR}/tools/plots.py)

add_executable(isolayer main.cpp)
target_link_libraries(isolayer PRIVATE isolayer_runner isolayer_viewer isolayer_post_io CLI11::CLI11)
