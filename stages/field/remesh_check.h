#pragma once
// Checking a remeshed surface against the valid surface it was remeshed from: everything a
// solid must be (closed, outward, no crossing or zero-area faces, the input's topology) and staying within a
// distance of the input (Hausdorff, both ways). The remesher (CGAL isotropic remeshing)
// knows none of this: it collapses edges across two sheets closer than its target edge and
// projects vertices onto the wrong one, so its output is checked, never trusted.
#include <Eigen/Core>
#include <vector>

#include "mesh.h"

namespace isolayer::field {

struct RemeshDefects {
  std::size_t crossing_pairs = 0;      // pairs of faces that intersect (not just share a vertex or edge)
  std::size_t degenerate_faces = 0;    // faces of zero area
  std::size_t far_points = 0;          // sample points farther than the tolerance from the other surface
  std::size_t border_edges = 0;        // the remeshed surface is not closed
  bool inward = false;                 // the remeshed surface encloses negative volume
  bool topology_changed = false;       // other connected components or another genus than the input
  double hausdorff_mm = 0;             // largest distance between the surfaces over the samples, both ways
  // Where the local defects are (corners of crossing and degenerate faces, far samples), mm:
  // the regions to keep as given when remeshing again.
  std::vector<Eigen::Vector3d> where;
  // A defect no local protection can mend: the surface is open, inside out or of another topology.
  bool global() const { return border_edges > 0 || inward || topology_changed; }
  bool ok() const { return !global() && crossing_pairs == 0 && degenerate_faces == 0 && far_points == 0; }
};

// Checks `remeshed` against `input`.
// @param input the surface before remeshing: closed, manifold, no crossing faces, no zero-area faces
// @param remeshed the surface after remeshing (any triangle mesh)
// @param tolerance_mm largest distance allowed between the two surfaces, mm. The distance is
//        sampled at the vertices and face centroids of each surface, measured to the other
//        (exactly, through an AABB tree): a lower bound of the Hausdorff distance that misses
//        only deviations inside faces away from their corners and centres.
// @return the defects found; ok() when there are none
// @throw InputError when `remeshed` is not a manifold surface (cgal::to_surface)
RemeshDefects check_remeshed(const TriangleMesh& input, const TriangleMesh& remeshed, double tolerance_mm);

}  // namespace isolayer::field
