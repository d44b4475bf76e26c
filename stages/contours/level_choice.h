#pragma once
// Choosing the next iso-level (Section 2.3, Eq. 10): the interval Δδ whose mean layer
// thickness, measured against the layer below along its PCA direction, equals the target.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "iso_contour.h"
#include "patches.h"
#include "process_defaults.h"

namespace isolayer::contours {

// The field on the part's surface that levels are taken of.
struct FieldSurface {
  const TriangleMesh& mesh;
  const Eigen::VectorXd& delta;   // δ* per vertex
  const Points3& normals;         // unit vertex normals
  MeshEdges edges;
  double delta_max;
  FieldSurface(const TriangleMesh& m, const Eigen::VectorXd& d, const Points3& n)
      : mesh(m), delta(d), normals(n), edges(mesh_edges(m)), delta_max(d.maxCoeff()) {}
  IsoContour contour(double level) const { return iso_contour(mesh, edges, delta, normals, level); }
};

// The layer below a new level, as Eq. 10 sees it: per patch its boundary points and its
// PCA direction d_p. For the base S0: the points of l0 and d_p = +Z.
struct LayerBelow {
  std::vector<Points3> patch_points;
  std::vector<Eigen::Vector3d> patch_dp;
};
LayerBelow layer_below(const IsoContour& contour, const std::vector<LayerPatch>& patches);

// Eq. 10: τ̄ = mean over the contour's points q_i of Δδ · sin(acos(d_p · n_i)), with d_p
// that of the patch below nearest to the point's loop.
double mean_thickness(const IsoContour& contour, double interval, const LayerBelow& below);

struct LevelChoiceOptions {
  double target_thickness = process_defaults::tau0_mm;  // τ0 = Δδ0, mm (process.tau0_mm)
  double tolerance = 0.01;        // |τ̄ - τ0| <= tolerance · τ0 ends the search
  int max_iterations = 12;
};

struct LevelStep {
  double level = 0;
  double interval = 0;
  double mean_thickness = 0;
  int iterations = 0;
  IsoContour contour;
};

// From level δ, the next level by the procedure's first inner loop: Δδ = Δδ0, then
// Δδ ← Δδ · Δδ0 / τ̄ until τ̄ matches; safeguarded by bisection, since τ̄(Δδ) need not be
// monotonic (flat overhangs give τ̄ = 0). nullopt when δ + Δδ reaches δ_max.
std::optional<LevelStep> next_level(const FieldSurface& surface, double delta, const LayerBelow& below,
                                    const LevelChoiceOptions& options);

}  // namespace isolayer::contours
