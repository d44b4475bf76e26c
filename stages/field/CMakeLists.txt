# The field stage: algorithm library, artefact I/O, thin main.
add_library(isolayer_field STATIC field.cpp field_params.cpp base_region.cpp mesh_preparation.cpp remesh_check.cpp exact_geodesics.cpp)
target_include_directories(isolayer_field PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolayer_field PUBLIC isolayer_common isolayer_meshio)

# field.h5 (field_result.h's value types), for the field stage and the stages that read it.
add_library(isolayer_field_io STATIC field_io.cpp)
target_include_directories(isolayer_field_io PUBLIC ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(isolayer_field_io PUBLIC isolayer_common PRIVATE nlohmann_json::nlohmann_json)

add_executable(isolayer-field main.cpp)
target_link_libraries(isolayer-field PRIVATE isolayer_field_io isolayer_field)
