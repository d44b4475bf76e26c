#pragma once
// The rings of a layer patch (Section 3, Fig. 13): the level sets of the geodesic distance
// from the patch's boundary at s_d/2, 3 s_d/2, 5 s_d/2, ..., so the outer bead's edge lies on
// the part's surface and neighbouring beads are one step-over apart. The distance is the
// same heat-method code as the field stage, with the boundary as the source.
#include <Eigen/Core>
#include <vector>

#include "heat_geodesics.h"
#include "mesh.h"
#include "process_defaults.h"

namespace isolayer::path {

// A ring: a closed polyline on the layer mesh (the last point joins the first). Per point
// an interpolated per-vertex vector (the offset q - q' to the supporting point, Fig. 14).
struct Ring {
  int level = 0;       // k: the ring lies at (k + 1/2) s_d from the boundary
  int component = -1;  // the component of {distance > level} the ring bounds, at its level
  int parent = -1;     // the component at level k - 1 that contains it (-1 at k = 0)
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> carried;  // the carried per-vertex vector, interpolated
};

struct RingOptions {
  double step_over = process_defaults::step_over_mm;  // s_d, mm
  HeatGeodesicsOptions geodesics{.intrinsic_delaunay = true};
  double first = -1;       // mm: ring k lies at first + k s_d from the boundary; negative: s_d/2 (the paper's)
};

// Geodesic distance from the boundary vertices (0 there), by the heat method on the intrinsic
// Delaunay triangulation by default: layer patches cut from the volume's tetrahedra have
// strongly obtuse triangles (angles to ~170°), on which the mesh's own cotangent weights
// made the distance collapse (heat_geodesics.h).
// @param layer the layer patch, mm; @param on_boundary one flag per vertex.
// @throw std::invalid_argument when no vertex is on the boundary.
Eigen::VectorXd boundary_distance(const TriangleMesh& layer, const std::vector<bool>& on_boundary,
                                  const HeatGeodesicsOptions& options = {.intrinsic_delaunay = true});

// Every ring of the layer, level by level, with `carried` (one row per vertex) interpolated
// linearly along the crossed edges. Rings that collapse to fewer than 3 points are skipped.
std::vector<Ring> rings(const TriangleMesh& layer, const Eigen::VectorXd& distance, const Points3& carried,
                        const RingOptions& options);

}  // namespace isolayer::path
