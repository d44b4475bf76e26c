# benchmarks
# isolayer-bench-field: times the field stage on one model (tools/bench/field.sh runs it on the models).
add_executable(isolayer-bench-field bench_field.cpp)
target_link_libraries(isolayer-bench-field PRIVATE isolayer_field isolayer_meshio CLI11::CLI11)
