#pragma once
// A dense voxel grid over a box (the verifier's frame for beads, the part's interior and the
// printed material), cones as the verifier's probes (the support cone that Eq. 1's HT
// threshold allows below a bead edge, the machine's printhead at a pose), and a
// min-pyramid over integer voxel values that answers "does a voxel whose value is below s have
// its centre inside this cone?" by visiting only the cells that can hold one.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "printhead.h"

namespace isolayer::verify {

using Cell = std::array<int, 3>;

struct GridFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // centre of voxel (0, 0, 0), mm
  double voxel = 1;                                  // edge length, mm
  Cell dims{0, 0, 0};

  std::size_t size() const { return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]); }
  std::size_t index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims[1]) + std::size_t(j)) * std::size_t(dims[0]) + std::size_t(i);
  }
  Eigen::Vector3d centre(int i, int j, int k) const { return origin + voxel * Eigen::Vector3d(i, j, k); }
  // The voxel whose cube holds `p` (possibly outside the grid).
  Cell cell(const Eigen::Vector3d& p) const;
  bool contains(const Cell& c) const {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < dims[0] && c[1] < dims[1] && c[2] < dims[2];
  }
};

// The frame of voxels of edge `voxel` covering the box [lo, hi] with `margin` voxels more on every side,
// its centres on the lattice (k + 1/2)·voxel.
// @throw InputError when it would hold more than `max_voxels` voxels (the message names the size).
GridFrame frame_around(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double voxel, int margin,
                       std::size_t max_voxels);

// A truncated cone: points p with t = (p - apex)·axis in [0, length] and distance from the axis
// line at most r0 + t·tan_half.
struct Cone {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  double r0 = 0;        // radius at the apex, mm
  double tan_half = 0;  // tangent of the half-angle (set with set_half_angle_tangent)
  double cos_half = 1;  // its cosine
  double length = 0;    // mm
  // Sets the radius-per-height and the half-angle's cosine together.
  void set_half_angle_tangent(double tan_half);
  bool contains(const Eigen::Vector3d& p) const;
  // False only where no point within `radius` of `c` is in the cone (a conservative test).
  bool may_touch(const Eigen::Vector3d& c, double radius) const;
  // The lowest z of the cone (its lowest point, at the apex or the far end).
  double lowest_z() const;
};

// Integer values on a grid (for the verifier: the print-order index of the first bead sample
// that filled each voxel, INT32_MAX where none did) and the minima over 2x2x2 blocks, level by
// level up to one cell.
class MinPyramid {
 public:
  static constexpr std::int32_t kEmpty = INT32_MAX;
  MinPyramid(const GridFrame& frame, std::vector<std::int32_t> values);
  const GridFrame& frame() const { return frame_; }
  const std::vector<std::int32_t>& values() const { return levels_.front(); }
  // Whether some voxel with value below `limit` has its centre inside `cone`.
  bool any_below(const Cone& cone, std::int32_t limit) const;
  // The same, returning the smallest such voxel's centre in `hit` (the first found in a fixed order).
  bool any_below(const Cone& cone, std::int32_t limit, Eigen::Vector3d& hit) const;
  // The same for the printhead at a pose (its eroded solids, common/machine/printhead.h).
  bool any_below(const machine::HeadChecker::Posed& head, std::int32_t limit, Eigen::Vector3d& hit) const;

 private:
  template <class Shape>
  bool search(const Shape& shape, std::int32_t limit, Eigen::Vector3d& hit) const;
  GridFrame frame_;
  std::vector<Cell> dims_;  // per level
  std::vector<std::vector<std::int32_t>> levels_;
};

}  // namespace isolayer::verify
