#include "flat_levels.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mesh_geometry.h"

namespace isolayer::slice {

std::vector<FlatLevel> flat_levels(const TriangleMesh& part, const Eigen::VectorXd& u, const FlatLevelOptions& o) {
  if (u.size() != part.V.rows()) throw std::invalid_argument("flat_levels: one field value per vertex expected");
  if (!(o.max_slope > 0) || !(o.bin > 0) || !(o.min_area > 0))
    throw std::invalid_argument("flat_levels: max_slope, bin and min_area must be positive");
  const Eigen::VectorXd area = face_areas(part);
  struct Face {
    double value, area;
  };
  std::vector<Face> flat;
  for (Eigen::Index f = 0; f < part.F.rows(); ++f) {
    const double a = u(part.F(f, 0)), b = u(part.F(f, 1)), c = u(part.F(f, 2));
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || !(area(f) > 0)) continue;
    // The gradient of the linear interpolant: ∇u = ((b - a) (n × e_ca) + (c - a) (n × e_ab)) / 2A
    // with e the edges opposite b and c (the cotangent-free form of the per-face gradient).
    const Eigen::Vector3d p0 = part.V.row(part.F(f, 0)).transpose(), p1 = part.V.row(part.F(f, 1)).transpose(),
                          p2 = part.V.row(part.F(f, 2)).transpose();
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
    const Eigen::Vector3d g = ((b - a) * n.cross(p0 - p2) + (c - a) * n.cross(p1 - p0)) / (2 * area(f));
    if (g.norm() <= o.max_slope) flat.push_back({(a + b + c) / 3, area(f)});
  }
  std::sort(flat.begin(), flat.end(), [](const Face& x, const Face& y) { return x.value < y.value; });
  // Runs of values each within `bin` of the one before: one flat level each.
  std::vector<FlatLevel> levels;
  for (std::size_t i = 0; i < flat.size();) {
    double sum = 0, weight = 0;
    std::size_t j = i;
    for (; j < flat.size() && (j == i || flat[j].value - flat[j - 1].value <= o.bin); ++j) {
      sum += flat[j].value * flat[j].area;
      weight += flat[j].area;
    }
    if (weight >= o.min_area) levels.push_back({sum / weight, weight});
    i = j;
  }
  return levels;
}

std::vector<double> level_stops(const std::vector<FlatLevel>& flats, double top, double min_gap) {
  std::vector<FlatLevel> stops;
  for (const FlatLevel& f : flats) {
    if (!(f.value >= min_gap && f.value <= top - min_gap)) continue;
    if (!stops.empty() && f.value - stops.back().value < min_gap) {
      if (f.area > stops.back().area) stops.back() = f;
      continue;
    }
    stops.push_back(f);
  }
  std::vector<double> values;
  for (const FlatLevel& s : stops) values.push_back(s.value);
  values.push_back(top);
  return values;
}

}  // namespace isolayer::slice
