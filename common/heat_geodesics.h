#pragma once
// Geodesic distance from a set of source vertices by the heat method (Crane, Weischedel,
// Wardetzky 2013), written on Eigen. Used for δ* (Eq. 2, the distance to the base) and for
// the in-layer distance from a layer's boundary that the path stage's rings follow.
//
// Why not CGAL's Heat_method_3: for several sources CGAL 5.5 fixes the constant of the
// Poisson solution per source (min over sources of |φ - φ_s|), which pulls distances near
// the sources towards zero. Here the sources are Dirichlet conditions (u = 1 for the heat
// flow, φ = 0 for the Poisson solve), so the source set is treated as one region.
#include <Eigen/Core>
#include <vector>

#include "mesh.h"

namespace isolayer {

struct HeatGeodesicsOptions {
  // Diffusion time t = time_factor · h², h the mean edge length (the paper's m = 1).
  double time_factor = 1.0;
  // Passes that integrate the normalised gradient of the previous answer again. They remove
  // the Poisson fit's shortening bias on irregular synthetic meshes, but measured against
  // exact geodesics on the real models they double the error (bunny: mean 0.40 -> 0.80 mm),
  // so the default is the plain heat method.
  int refinements = 0;
  // Solve on the intrinsic Delaunay triangulation (intrinsic_delaunay.h) instead of the
  // mesh's own. On a mesh with strongly obtuse triangles the extrinsic cotangent weights go
  // negative, M + tK loses the maximum principle, and the heat u — about e^(-d/√t), 1e-9 at
  // 20 mm with t = h² — comes out negative far from the sources; its gradient then points
  // backwards and the distance collapses (a bunny volume-layer patch: 422 of 2944 vertices
  // with u < 0, distance max 13.9 mm against ~21). The Delaunay weights are never negative.
  bool intrinsic_delaunay = false;
};

// Distance from every vertex to the nearest source vertex along the surface; exactly 0 on
// the sources. The mesh must be connected to the sources. Both solves share one symbolic
// factorisation (the same sparsity pattern), each is factorised once.
// @throw std::invalid_argument when `sources` is empty
// @throw std::runtime_error when a factorisation fails (a degenerate mesh)
Eigen::VectorXd heat_geodesics(const TriangleMesh& mesh, const std::vector<int>& sources,
                               const HeatGeodesicsOptions& options = {});

}  // namespace isolayer
