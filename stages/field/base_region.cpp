#include "base_region.h"

#include <cmath>
#include <numbers>

#include "error.h"

namespace isolayer::field {

BaseRegion find_base(const TriangleMesh& m, const BaseOptions& options, const std::string& what) {
  BaseRegion b;
  const double z_min = m.V.col(2).minCoeff();
  const double extent = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  const double tol = 1e-6 * extent;  // relative, so that float STL coordinates on z_min count
  const double cos_max = std::cos(options.max_angle_deg * std::numbers::pi / 180.0);
  const auto N = face_normals(m);
  const Eigen::VectorXd A = face_areas(m);
  b.z = z_min;
  b.face_is_base.assign(static_cast<std::size_t>(m.F.rows()), false);
  b.vertex_is_base.assign(static_cast<std::size_t>(m.V.rows()), false);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    bool on_plane = -N(f, 2) >= cos_max;
    for (int k = 0; k < 3 && on_plane; ++k) on_plane = m.V(m.F(f, k), 2) - z_min <= tol;
    if (!on_plane) continue;
    b.face_is_base[static_cast<std::size_t>(f)] = true;
    ++b.face_count;
    b.area += A(f);
    for (int k = 0; k < 3; ++k) b.vertex_is_base[static_cast<std::size_t>(m.F(f, k))] = true;
  }
  if (b.face_count == 0) {
    char hint[160];
    std::snprintf(hint, sizeof hint, "%.3f", z_min + std::max(1.0, 0.02 * extent));
    throw InputError(what + ": no flat base: no face lies on the lowest plane z = " + std::to_string(z_min) +
                     " facing down; cut one with --set field.cut_base_z=" + hint + " (or rotate with field.rotate_deg)");
  }
  try {
    b.l0 = boundary_loops(m, b.face_is_base);
  } catch (const std::runtime_error& e) {
    throw InputError(what + ": the base region's boundary is not a set of simple loops (" + e.what() + ")");
  }
  return b;
}

}  // namespace isolayer::field
