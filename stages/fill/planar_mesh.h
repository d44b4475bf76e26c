#pragma once
// A planar triangle mesh and the polygon it fills: the value types of the fill stage's 2D
// triangulators (Section 2.2, Fig. 8-9).
#include <Eigen/Core>
#include <vector>

namespace isolayer::fill {

using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A polygon with holes: loop 0 is the outer boundary, counter-clockwise; loops 1.. are
// holes, clockwise, inside it and apart from each other. Points are not repeated.
struct PolygonWithHoles {
  std::vector<Points2> loops;
};

// The triangulation of a polygon. The first vertices are the polygon's own, loop after
// loop in order; vertices the triangulator adds follow. `boundary_source[v]` says where a
// boundary vertex lies: {loop, edge index i, t} meaning point i + t·(point i+1 - point i)
// of that loop (t = 0 for the polygon's own vertices); interior vertices have loop = -1.
struct PlanarMesh {
  Points2 vertices;
  Triangles triangles;  // counter-clockwise
  struct BoundarySource {
    int loop = -1;
    int edge = 0;
    double t = 0;
  };
  std::vector<BoundarySource> boundary_source;
};

}  // namespace isolayer::fill
