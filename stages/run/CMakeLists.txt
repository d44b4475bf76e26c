# The runner: `isolayer run`.
add_library(isolayer_runner STATIC runner.cpp report.cpp child_process.cpp)
target_include_directories(isolayer_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_runner PUBLIC isolayer_common nlohmann_json::nlohmann_json)

add_executable(isolayer main.cpp)
target_link_libraries(isolayer PRIVATE isolayer_runner CLI11::CLI11)
