# A stage's artefact I/O library (isolayer_<stage>_io) links only common/ and reads and writes
# value types kept in headers of their own, so that a later stage reading the artefact links
# none of the algorithms that made it. Those libraries export the stages/ folder itself:
# their headers are included by folder ("slice/slice_io.h"), as libigl's <igl/...>.
add_subdirectory(field)
add_subdirectory(contours)
add_subdirectory(fill)
add_subdirectory(harmonic)
add_subdirectory(run)
add_subdirectory(slice)
add_subdirectory(path)
add_subdirectory(post)
add_subdirectory(verify)
