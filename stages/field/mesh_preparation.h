#pragma once
// Getting a part ready for the field: orient and size it, cut a flat base where it has none,
// and remesh where long thin triangles would spoil geodesics and contours.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "base_region.h"
#include "mesh.h"

namespace isolayer::field {

// Rotation about x, then y, then z (degrees), then a uniform scale about the origin.
Eigen::Matrix4d orientation_transform(const std::array<double, 3>& rotate_deg, double scale);
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix4d& transform);

// Clips away everything below z = cut_z and closes the cut with a planar cap
// (CGAL PMP::clip with clip_volume). Throws InputError when the plane misses the part.
TriangleMesh cut_below(const TriangleMesh& mesh, double cut_z, const std::string& what);

struct RemeshOptions {
  double target_edge = 1.0;  // mm
  double max_aspect = 8.0;   // a face whose longest edge / shortest height exceeds this is remeshed
  double max_edge_factor = 4.0;  // and so is one with an edge longer than this × target_edge
  int iterations = 3;
  double sharp_angle_deg = 60.0;  // dihedral angles sharper than this are kept as creases
  BaseOptions base;               // the base rim is always kept as a crease
};

struct RemeshReport {
  std::size_t faces_needing = 0;   // faces that failed the quality test
  std::size_t faces_remeshed = 0;  // faces in the remeshed region (with its one-ring margin)
  std::size_t degenerate_removed = 0;  // zero-area faces removed first
  std::size_t faces_before = 0, faces_after = 0;
  double target_edge = 0;  // the edge length used: the option, or the median edge if finer
};

// Faces that fail the quality test: too long an edge or too thin.
std::vector<bool> faces_needing_remesh(const TriangleMesh& mesh, const RemeshOptions& options);

// Isotropic remeshing (CGAL) of the faces that need it and a one-ring margin around them,
// creases (the base rim among them) constrained so the base stays exactly planar. With
// `everywhere`, the whole surface is remeshed.
TriangleMesh remeshed(const TriangleMesh& mesh, const RemeshOptions& options, bool everywhere, RemeshReport& report);

}  // namespace isolayer::field
