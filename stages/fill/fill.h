#pragma once
// The fill stage's algorithm (Section 2.2, Fig. 7-9): per layer patch, resample its loops
// on closed splines, flatten them (Eq. 6), and triangulate the planar region.
#include <string>
#include <vector>

#include "flatten.h"
#include "pca.h"
#include "planar_mesh.h"
#include "process_defaults.h"
#include "spline.h"

namespace isolayer::fill {

enum class TriangulationMethod { DelaunayRefinement, AdvancingFront };

struct FillOptions {
  // mm; fill.edge_mm, whose default "none" is process.step_over_mm
  double target_edge = process_defaults::step_over_mm;
  double max_chordal_error = 0.05;  // ε0, mm (fill.chordal_error_mm)
  TriangulationMethod method = TriangulationMethod::DelaunayRefinement;
};

struct FilledPatch {
  PrincipalFrame frame;            // of the resampled loops; d_p oriented like the contour patch's
  Flattening flattening = Flattening::Projection;
  PlanarMesh planar;
  Points3 position;                // per planar vertex: on the boundary its 3D point on the
                                   // loop's spline, inside the frame's lift of the 2D point
  std::vector<bool> on_boundary;
  double chordal_error = 0;        // largest over the patch's loops
};

// `loops`: the patch's contour loops (mm), outer first. `contour_dp`: the contour patch's d_p,
// whose sign is kept so that layers face the same way as their contours.
// @throw std::runtime_error when resampling cannot bring a loop's chordal error under
//        options.max_chordal_error, or when the triangulation fails (delaunay_refinement.h)
FilledPatch fill_patch(const std::vector<Points3>& loops, const Eigen::Vector3d& contour_dp, const FillOptions& options);

}  // namespace isolayer::fill
