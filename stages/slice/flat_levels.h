#pragma once
// Where the part's surface lies along a level of the volume field (issue 16): flat tops (and
// undersides) that the field's fronts reach all at once, such as a CAD block's top face. A
// level placed a little above such a face is cut away with the part's outside, and the slab
// between the level below and the face is never printed (on tests/data/parts/block_boss.stl
// the level at 6.02 mm over the block's 6 mm top lost a 0.48 mm slab, 6 % of the part). The
// decomposition places a level on each such value instead (as planar slicers end a layer on a
// flat top), spacing the levels between two of them evenly.
#include <Eigen/Core>
#include <vector>

#include "mesh.h"

namespace isolayer::slice {

struct FlatLevelOptions {
  double max_slope = 0.0875;  // |∇u| along a face (tan 5°): a face tilted less than this from the level lies along it
  double bin = 0.05;        // mm: faces whose field values lie within this of each other form one flat level
  double min_area = 10;     // mm²: a flat level smaller than this is left alone (its slab is below a bead's reach)
};

struct FlatLevel {
  double value = 0;  // mm: the field there (area-weighted mean)
  double area = 0;   // mm² of surface lying along it
};

// The flat levels of the field `u` (one value per vertex of `part`, finite inside its grid),
// in increasing value.
// @param part the part's surface, mm; @param u the field at its vertices, mm
// @throw std::invalid_argument where u does not have one value per vertex, or the options are
// not positive
std::vector<FlatLevel> flat_levels(const TriangleMesh& part, const Eigen::VectorXd& u, const FlatLevelOptions& options);

// The values the decomposition must place a level on: each flat level at least `min_gap`
// above the previous stop (of two closer than that, the larger area is kept; none within
// min_gap of 0 or of top), then top itself. Between two stops the levels are spaced evenly.
// @param top mm, the last level; @param min_gap mm, the thinnest interval allowed (τ_l)
// @return increasing, ending with top
std::vector<double> level_stops(const std::vector<FlatLevel>& flats, double top, double min_gap);

}  // namespace isolayer::slice
