#pragma once
// Grouping the loops of one level into layer patches: each patch is one connected
// cross-section of the solid, an outer loop and the loops of its holes.
#include <vector>

#include "iso_contour.h"
#include "pca.h"

namespace isolayer::contours {

struct LayerPatch {
  std::vector<int> loops;  // indices into the level's loops: the outer one first, then holes
  PrincipalFrame frame;    // PCA of the patch's loop points (Eq. 6); dp oriented so that the
                           // outer loop runs counter-clockwise seen from +dp (towards growth)
};

// Loops can share a patch only if they bound the same component of the surface above the
// level and the same component below it. Among those, projected along their common PCA
// direction, a loop inside another with opposite winding is a hole of the innermost such
// loop; loops lying apart (or nested with equal winding) are separate patches. Patches are
// listed by their outer loop's index.
std::vector<LayerPatch> group_patches(const IsoContour& contour);

// Signed area of a closed 2D polygon (positive counter-clockwise).
double signed_area(const std::vector<Eigen::Vector2d>& polygon);
// Whether p lies inside the closed polygon (even-odd rule).
bool inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

}  // namespace isolayer::contours
