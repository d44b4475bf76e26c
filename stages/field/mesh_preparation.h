#pragma once
// Getting a part ready for the field: orient and size it, cut a flat base where it has none,
// and remesh where long thin triangles would spoil geodesics and contours.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "base_region.h"
#include "field_result.h"
#include "mesh.h"
#include "process_defaults.h"

namespace isolayer::field {

// Rotation about x, then y, then z (degrees), then a uniform scale about the origin.
Eigen::Matrix4d orientation_transform(const std::array<double, 3>& rotate_deg, double scale);
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix4d& transform);

// Clips away everything below z = cut_z and closes the cut with a planar cap
// (CGAL PMP::clip with clip_volume). Throws InputError when the plane misses the part.
TriangleMesh cut_below(const TriangleMesh& mesh, double cut_z, const std::string& what);

struct RemeshOptions {
  double target_edge = process_defaults::step_over_mm;  // mm; field.remesh_edge_mm, whose default "none" is process.step_over_mm
  double max_aspect = 8.0;   // a face whose longest edge / shortest height exceeds this is remeshed
  double max_edge_factor = 4.0;  // and so is one with an edge longer than this × target_edge
  int iterations = 3;
  double sharp_angle_deg = 60.0;  // dihedral angles sharper than this are kept as creases
  BaseOptions base;               // the base rim is always kept as a crease
  // The remeshed surface stays this close to the input (check_remeshed), mm; by default
  // tolerance_factor × the target edge in use: the chord error h²/8R of edges h on a
  // surface of curvature radius R reaches 0.3 h where R is down to about h/2.4, so only
  // detail finer than the edges asks for is kept as given.
  std::optional<double> tolerance;
  double tolerance_factor = 0.3;
  int max_attempts = 4;           // remeshings tried, each keeping more around the defects as given
};

// Faces that fail the quality test: too long an edge or too thin.
std::vector<bool> faces_needing_remesh(const TriangleMesh& mesh, const RemeshOptions& options);

// Isotropic remeshing (CGAL) of the faces that need it and a one-ring margin around them,
// creases (the base rim among them) constrained so the base stays exactly planar, that never
// breaks a valid mesh: every result is checked (check_remeshed: no crossing or zero-area
// faces, closed, outward, same topology, within options.tolerance of the input both ways).
// Where it fails, the input faces near the defects are kept as given and the rest remeshed
// again, the kept neighbourhood doubling each time (first one target edge around each
// defect); after options.max_attempts failures the mesh is returned as given. All of it is
// counted in `report`.
// @param mesh a valid solid (read_solid's checks, or check_solid after a cut)
// @param options target edge and tolerance in mm; `base` finds the rim to keep
// @param everywhere remesh the whole surface, not only the faces that need it
// @param report filled with the counts above
// @return a valid solid: the remeshed one, or `mesh` itself
// @throw InputError when `mesh` has no flat base (find_base)
TriangleMesh remeshed(const TriangleMesh& mesh, const RemeshOptions& options, bool everywhere, RemeshReport& report);

}  // namespace isolayer::field
