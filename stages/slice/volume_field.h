#pragma once
// The geodesic distance from the base inside the solid (issue 16): a second field beside the
// paper's surface field δ* (Eq. 2), whose level sets are the layers. The part's interior is
// voxelized (OpenVDB's signed distance of the mesh), and the eikonal equation |∇u| = 1 is
// solved on the interior nodes by fast marching from the base (u = height above the base
// plane on the lowest interior nodes), with the second-order upwind update (Sethian 1999:
// the three-point one-sided difference where two known nodes lie upwind along an axis, else
// the first-order one): within a voxel of the exact distance round reflex edges and spheres,
// where the first-order update was up to 1.5 voxels over.
// Paths never leave the solid: an interior node is only updated from interior nodes. The
// field is then extended a few voxels outside the part (from inside values, never back into
// them), so that its level sets reach through the part's surface and can be clipped to it.
//
// Since |∇u| = 1, levels Δ apart are Δ apart everywhere (the layer thickness is the interval,
// which Eq. 10 asks for) and every point lies right above the level below along ∇u: support
// by construction, except where fronts from several branches meet (a crease, where ∇u jumps).
// Where they meet head-on (the top of a ring, between a horse's legs) the last levels of both
// face each other across a closing gap, and no printhead fits in it. The rise λ tilts every
// level's normal up, ∇(u + λ z) = ∇u + λ e_z, so that such fronts meet in a valley opening
// upwards, each wall atan λ from vertical, whose bottom a head near vertical can reach; the
// levels stay supported wherever |∇u + λ e_z| > 0 (always, for λ < 1), at thickness
// Δ / |∇u + λ e_z|: Δ / (1 + λ) rising, Δ / (1 - λ) falling. The cost: at a face turned
// down, the layer's edge leans out by λ over what it rests on.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mesh.h"
#include "process_defaults.h"

namespace isolayer::slice {

namespace slice_defaults {
// The rise λ of the volume field (slice.volume_rise), chosen by measurement: at 0.6, 0.75 and
// 0.9 on the ring, arch ring, kitten, horse, ogre and mushroom (README, "Layers that leave the
// head room"), 0.75 (walls 36.9° from vertical) left the fewest collisions and unsupported beads.
inline constexpr double volume_rise = 0.75;
}  // namespace slice_defaults

struct VolumeFieldOptions {
  // mm: node spacing h; slice.volume_voxel_mm, whose default "none" is process.tau_min_mm
  double voxel = process_defaults::tau_min_mm;
  int outside_band = 3;  // voxels: how far the field is extended outside the part
  bool second_order = true;  // the second-order update where two upwind nodes are known (else first order only)
  // λ, dimensionless, 0 <= λ < 1: the field returned is u + λ (z - base_z), so that where two
  // fronts meet head-on (a ring's top) their levels meet in a valley opening upwards at atan λ
  // from vertical instead of face to face; |∇| then lies in [1 - λ, 1 + λ].
  double rise = slice_defaults::volume_rise;
};

// Values on a regular grid of nodes, node (i, j, k) at origin + h (i, j, k).
struct VolumeField {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double h = 0;
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::vector<float> u;    // per node: geodesic distance from the base (mm); +inf where not reached or not computed
  std::vector<float> sdf;  // per node: signed distance to the part's surface (mm), negative inside; exact within outside_band + 1 voxels, ±(outside_band + 1) voxels beyond
  std::size_t inside_nodes = 0, seed_nodes = 0;
  std::size_t unreached_nodes = 0;  // interior nodes no path inside the grid reaches (necks thinner than a voxel)

  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const { return i + nx * (j + ny * k); }
  Eigen::Vector3d position(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return origin + h * Eigen::Vector3d(double(i), double(j), double(k));
  }
  // Trilinear interpolation of u at p over the corners where it is known (weights of the
  // others dropped); +inf where no corner is known or p lies off the grid.
  double sample(const Eigen::Vector3d& p) const { return interpolate(u, p); }
  // Trilinear interpolation of the signed distance at p (+inf off the grid).
  double sample_sdf(const Eigen::Vector3d& p) const { return interpolate(sdf, p); }
  // The field's gradient at p (1/mm · mm = dimensionless), by central differences one node
  // apart (one-sided where a side is unknown); nullopt where neither side is known on an axis.
  std::optional<Eigen::Vector3d> gradient(const Eigen::Vector3d& p) const;

 private:
  double interpolate(const std::vector<float>& values, const Eigen::Vector3d& p) const;
};

// @param part the solid: closed, outward oriented (mm)
// @param base_z the base plane S0 (mm); the part lies above it
// @param options voxel size (mm) and outer band (voxels)
// @note deterministic: the fast-marching heap orders equal values by node index
// @throw InputError when no interior node lies within a voxel of the base (the part is
// thinner than a voxel there: choose a smaller slice.volume_voxel_mm)
VolumeField solve_volume_field(const TriangleMesh& part, double base_z, const VolumeFieldOptions& options);

}  // namespace isolayer::slice
