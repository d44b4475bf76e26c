add_subdirectory(field)
add_subdirectory(contours)
add_subdirectory(fill)
add_subdirectory(run)
