#include "fill.h"

#include <stdexcept>

#include "advancing_front.h"
#include "delaunay_refinement.h"

namespace isolayer::fill {

FilledPatch fill_patch(const std::vector<Points3>& loops, const Eigen::Vector3d& contour_dp, const FillOptions& o) {
  FilledPatch out;
  std::vector<ClosedSpline> splines;
  std::vector<ResampledLoop> resampled;
  Eigen::Index total = 0;
  for (const Points3& loop : loops) {
    splines.emplace_back(loop);
    resampled.push_back(resample(splines.back(), o.target_edge, o.max_chordal_error));
    out.chordal_error = std::max(out.chordal_error, resampled.back().chordal_error);
    total += resampled.back().points.rows();
  }
  if (out.chordal_error > o.max_chordal_error)
    throw std::runtime_error("resampling could not bring the chordal error under ε0");
  Points3 all(total, 3);
  total = 0;
  for (const auto& r : resampled) {
    all.middleRows(total, r.points.rows()) = r.points;
    total += r.points.rows();
  }
  out.frame = principal_frame(all);  // Eq. 6 on the resampled points
  if (out.frame.dp.dot(contour_dp) < 0) out.frame.flip();

  std::vector<Points3> points;
  for (const auto& r : resampled) points.push_back(r.points);
  const FlatPatch flat = flatten(points, out.frame);
  out.flattening = flat.method;
  if (o.method == TriangulationMethod::AdvancingFront) {
    out.planar = advancing_front(flat.polygon, {o.target_edge, true});
  } else {
    // CGAL bounds the longest edge; 1.5 × the target makes the mean edge about the target.
    out.planar = delaunay_refinement(flat.polygon, {1.5 * o.target_edge, 0.125});
  }
  // 3D positions: boundary vertices from the loop's spline (also those refinement added on a
  // boundary edge: at the arc length between the edge's ends, not on the straight chord).
  const Eigen::Index n = out.planar.vertices.rows();
  out.position.resize(n, 3);
  out.on_boundary.assign(static_cast<std::size_t>(n), false);
  for (Eigen::Index v = 0; v < n; ++v) {
    const auto& src = out.planar.boundary_source[static_cast<std::size_t>(v)];
    if (src.loop < 0) {
      out.position.row(v) = out.frame.lift(out.planar.vertices.row(v).transpose()).transpose();
      continue;
    }
    const ResampledLoop& r = resampled[static_cast<std::size_t>(src.loop)];
    const std::size_t i = static_cast<std::size_t>(src.edge), j = (i + 1) % r.arc.size();
    const double s0 = r.arc[i], s1 = j == 0 ? splines[static_cast<std::size_t>(src.loop)].length() : r.arc[j];
    out.position.row(v) = src.t == 0 ? Eigen::RowVector3d(r.points.row(static_cast<Eigen::Index>(i)))
                                     : Eigen::RowVector3d(splines[static_cast<std::size_t>(src.loop)].at(s0 + src.t * (s1 - s0)).transpose());
    out.on_boundary[static_cast<std::size_t>(v)] = true;
  }
  return out;
}

}  // namespace isolayer::fill
