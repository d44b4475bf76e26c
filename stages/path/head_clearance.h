#pragma once
// Whether the printhead, at a nozzle pose, stays clear of the material printed before the
// layer patch being planned (the paper's first named limitation, Section 5, Fig. 28(a): local
// interference) and of the build plate: the machine's head (common/machine/printhead.h: its
// solids swept about the axis, eroded by the collision tolerance, covered by pieces refined
// until clear or a hit) against these obstacles.
//
// The printed material is the union of the printed layers' top surfaces (slice.h5's final layer
// meshes, one exact triangle hierarchy each, common/printed_part): material lies between
// stacked layer surfaces at most τ_u apart, so a solid none of whose points is near a printed
// surface, and that is not wholly inside one layer, holds none. "Clear" is exact; a hit means
// a printed surface or the plate within the checker's resolution of the eroded head.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "machine.h"
#include "printhead.h"
#include "surface_trees.h"

namespace isolayer::path {

using machine::HeadHit;

// The printed surfaces one layer patch's head must clear (those printed before it) and the plate.
class HeadClearance {
 public:
  // @param before  the hierarchies of the surfaces printed before the patch (not owned: they
  //                must outlive this object), in any order
  // @param checker the machine's head check (not owned)
  // @param plate   the build plate (part frame, its top at z = 0)
  HeadClearance(std::vector<const part::TriangleHierarchy*> before, const machine::HeadChecker& checker,
                const machine::BuildPlate& plate);

  // Whether the head at `tip` (mm, part frame) with unit `axis` (from the tip up the nozzle)
  // stays clear, and where not, what the deciding piece met.
  // @note one object is not to be shared between threads (check() keeps scratch space and a
  // query count); plan_patch makes one per layer patch.
  HeadHit check(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis) const;

  // Bounded triangle and plate queries check() has made so far (the cost figure of the report).
  std::size_t queries() const { return queries_; }

 private:
  class Near;
  std::vector<const part::TriangleHierarchy*> before_;
  const machine::HeadChecker* checker_;
  machine::BuildPlate plate_;
  mutable std::size_t queries_ = 0;
  mutable std::vector<const part::TriangleHierarchy*> near_;  // scratch: surfaces within reach of one pose
};

}  // namespace isolayer::path
