#pragma once
// Mesh input and output for STL (ASCII and binary), OBJ, PLY and OFF, through CGAL's readers
// and Polygon_mesh_processing repair, with the validation a process planner needs: the
// solid must be one closed, manifold, non-self-intersecting body with a volume. Every
// failure is an InputError whose message names the file and the problem.
#include <filesystem>
#include <string>
#include <vector>

#include "mesh.h"

namespace isolayer {

struct MeshReadReport {
  std::size_t input_points = 0;
  std::size_t input_polygons = 0;
  std::size_t merged_points = 0;          // duplicate points merged by the soup repair
  std::size_t removed_polygons = 0;       // degenerate or duplicate polygons removed by it
  std::size_t triangulated_polygons = 0;  // polygons of more than three vertices split
  bool reoriented = false;                // the mesh faced inwards and was turned outwards
  int genus = 0;
  double volume_mm3 = 0;
  std::vector<std::string> notes;  // one human line per repair done
};

struct LoadedMesh {
  TriangleMesh mesh;
  MeshReadReport report;
};

// Reads and validates a solid. Throws InputError.
LoadedMesh read_solid(const std::filesystem::path& path);

// Checks that an in-memory mesh is one closed, manifold, outward, non-self-intersecting
// body with a volume (after cutting or remeshing); throws InputError prefixed by `what`.
void check_solid(const TriangleMesh& mesh, const std::string& what);

// Writes a mesh in the format its extension names (.stl binary, .obj, .ply, .off).
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace isolayer
