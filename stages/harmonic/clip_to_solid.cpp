#include "clip_to_solid.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <functional>

#include "cgal_surface.h"

namespace isolayer::harmonic {

using cgal::Kernel;
using cgal::Point;
using cgal::Surface;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

struct SolidClipper::Impl {
  Surface part;
  Tree tree;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Surface, Kernel, CGAL::Default, Tree>> side;
};

SolidClipper::SolidClipper(const TriangleMesh& part) : impl_(std::make_unique<Impl>()) {
  impl_->part = cgal::to_surface(part);
  impl_->tree.insert(faces(impl_->part).first, faces(impl_->part).second, impl_->part);
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<Surface, Kernel, CGAL::Default, Tree>>(impl_->tree);
}

SolidClipper::~SolidClipper() = default;

std::size_t SolidClipper::outside_vertices(const TriangleMesh& layer, const std::vector<bool>& on_boundary,
                                          double tolerance) const {
  // Each vertex is an independent ray and distance query (the tree is built up front, so the
  // queries are thread-safe); a count does not depend on the order.
  return tbb::parallel_reduce(
      tbb::blocked_range<Eigen::Index>(0, layer.V.rows()), std::size_t{0},
      [&](const tbb::blocked_range<Eigen::Index>& r, std::size_t count) {
        for (Eigen::Index v = r.begin(); v != r.end(); ++v)
          if (!on_boundary[static_cast<std::size_t>(v)] && outside(layer.V.row(v), tolerance)) ++count;
        return count;
      },
      std::plus<>());
}

bool SolidClipper::outside(const Eigen::RowVector3d& q, double tolerance) const {
  const Point p(q(0), q(1), q(2));
  return (*impl_->side)(p) == CGAL::ON_UNBOUNDED_SIDE && impl_->tree.squared_distance(p) > tolerance * tolerance;
}

double SolidClipper::distance_outside(const Eigen::RowVector3d& q) const {
  const Point p(q(0), q(1), q(2));
  if ((*impl_->side)(p) != CGAL::ON_UNBOUNDED_SIDE) return 0;
  return std::sqrt(CGAL::to_double(impl_->tree.squared_distance(p)));
}

TriangleMesh SolidClipper::clipped(const TriangleMesh& layer, double tolerance) const {
  // Keep the faces whose centroid and corners are inside (or within the tolerance of) the
  // part, then drop the vertices no face uses. The cut follows the layer's edges, so it is
  // as fine as the layer mesh (an exact cut along the part's surface would need a
  // corefinement of the open layer with the part; CGAL 5.5's clip kept the wrong side of
  // layers whose boundary lies on the clipper, so it is not used).
  std::vector<char> keep(static_cast<std::size_t>(layer.F.rows()), 0);
  tbb::parallel_for(Eigen::Index{0}, layer.F.rows(), [&](Eigen::Index f) {
    const Eigen::RowVector3d c = (layer.V.row(layer.F(f, 0)) + layer.V.row(layer.F(f, 1)) + layer.V.row(layer.F(f, 2))) / 3.0;
    bool inside = !outside(c, tolerance);
    for (int k = 0; k < 3 && inside; ++k) inside = !outside(layer.V.row(layer.F(f, k)), tolerance);
    keep[static_cast<std::size_t>(f)] = inside;
  });
  std::vector<int> kept_faces;
  for (Eigen::Index f = 0; f < layer.F.rows(); ++f)
    if (keep[static_cast<std::size_t>(f)]) kept_faces.push_back(static_cast<int>(f));
  std::vector<int> new_index(static_cast<std::size_t>(layer.V.rows()), -1);
  TriangleMesh out;
  out.F.resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  int n = 0;
  for (std::size_t i = 0; i < kept_faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& id = new_index[static_cast<std::size_t>(layer.F(kept_faces[i], k))];
      if (id < 0) id = n++;
      out.F(static_cast<Eigen::Index>(i), k) = id;
    }
  out.V.resize(n, 3);
  for (Eigen::Index v = 0; v < layer.V.rows(); ++v)
    if (new_index[static_cast<std::size_t>(v)] >= 0) out.V.row(new_index[static_cast<std::size_t>(v)]) = layer.V.row(v);
  return out;
}

}  // namespace isolayer::harmonic
