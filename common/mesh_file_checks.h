#pragma once
// Checks of a mesh file's bytes before (and after) CGAL's readers see them. CGAL's readers
// trust the counts a header declares (and allocate for them), skip words they do not know,
// and fail without saying why; these checks find the first problem and name it, so that a
// bad file gives one line saying what is wrong and where. No CGAL here.
#include <filesystem>
#include <string>

namespace isolayer {

// Checks the file against the format its extension names (".stl", ".obj", ".ply", ".off",
// lower case): content of another format, a binary STL whose size disagrees with its face
// count, ASCII STL grammar, non-finite coordinates, PLY and OFF headers (unknown property
// types, counts the file cannot hold). Throws InputError naming the file.
void check_mesh_file(const std::filesystem::path& path, const std::string& ext);

// After CGAL's OBJ reader refused a file: the first problem seen, or "" if none is.
std::string obj_problem(const std::filesystem::path& path);

}  // namespace isolayer
