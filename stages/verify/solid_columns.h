#pragma once
// Where a closed surface's solid is, column by column: the crossings of the vertical line
// through each voxel column's centre with the surface, with the sign of each crossing, so that
// inside-ness at any height of a column is a winding number (robust to touching and duplicate
// crossings, exact up to floating point). The verifier's interior (coverage, beads outside the
// part) and its planar baseline both read it.
#include <vector>

#include "mesh.h"
#include "voxel_grid.h"

namespace isolayer::verify {

class SolidColumns {
 public:
  // @param surface closed, consistently outward-oriented triangle mesh (mm)
  // @param frame   the voxel columns: (i, j) is the vertical line through frame.centre(i, j, ·)
  // @note The lines are moved off the columns' centres by a few 1e-7 voxels so that no line
  //       passes exactly through a mesh vertex or edge of a regular part.
  SolidColumns(const TriangleMesh& surface, const GridFrame& frame);

  // Whether height z of column (i, j) is inside the solid (winding number above 0).
  bool inside(int i, int j, double z) const;
  // Per voxel of the frame (GridFrame::index order): 1 where its centre is inside.
  std::vector<unsigned char> interior() const;

 private:
  struct Crossing {
    double z;
    int sign;  // +1 entering the solid going up (a face facing down), -1 leaving
  };
  GridFrame frame_;
  std::vector<std::vector<Crossing>> columns_;  // sorted by z
};

}  // namespace isolayer::verify
