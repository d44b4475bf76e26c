#pragma once
// What the field stage computes and field.h5 holds (schemas/field.json): the part as used, its
// base S0 with the contour l0, δ* per vertex and what remeshing did. Value types with no
// algorithm behind them, so that readers of field.h5 (field_io.h) link only common/.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "field_method.h"
#include "mesh.h"
#include "mesh_geometry.h"

namespace isolayer::field {

// The planar base S0 and its boundary l0 (Section 2.1), as find_base (base_region.h) finds it.
struct BaseRegion {
  std::vector<bool> face_is_base;
  std::vector<bool> vertex_is_base;
  Loops l0;           // boundary loops of S0, vertex indices
  double z = 0;       // the base plane
  double area = 0;    // mm²
  std::size_t face_count = 0;
};

// What remesh (mesh_preparation.h) did to the part.
struct RemeshReport {
  std::size_t faces_needing = 0;   // faces that failed the quality test
  std::size_t faces_remeshed = 0;  // faces in the remeshed region (with its one-ring margin), protected ones excluded
  std::size_t degenerate_removed = 0;  // zero-area faces removed first
  std::size_t faces_before = 0, faces_after = 0;
  double target_edge = 0;  // the edge length used: the option, or the median edge if finer
  double tolerance = 0;    // mm: the distance to the input allowed (the option, or the factor × target_edge)
  int attempts = 0;        // remeshings run: 1 when the first one passed the checks
  // What the checks found in the first remeshing (0 when it passed).
  std::size_t first_crossing_pairs = 0, first_far_points = 0, first_degenerate_faces = 0;
  std::size_t faces_kept = 0;    // faces of the region kept as given because remeshing them broke the mesh
  std::size_t regions_kept = 0;  // edge-connected clusters of those faces
  bool kept_input = false;       // no remeshing passed the checks: the mesh is used as given
  double hausdorff_mm = 0;       // sampled distance between the mesh used and the input (check_remeshed)
};

struct FieldResult {
  TriangleMesh mesh;                 // as used: part frame, base on z = 0
  Eigen::Matrix4d transform;         // input coordinates -> part frame
  BaseRegion base;
  FieldMethod method = FieldMethod::Heat;
  Eigen::VectorXd delta;             // δ* per vertex, mm
  double delta_max = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> normals;  // unit vertex normals
  RemeshReport remesh;
  bool cut = false;
  std::vector<std::string> notes;    // what was done to the mesh, one line each
};

}  // namespace isolayer::field
