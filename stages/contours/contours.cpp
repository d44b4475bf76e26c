#include "contours.h"

#include "log.h"

namespace isolayer::contours {

LayerBelow base_layer(const TriangleMesh& mesh, const std::vector<std::int64_t>& l0) {
  LayerBelow b;
  Points3 pts(static_cast<Eigen::Index>(l0.size()), 3);
  for (std::size_t i = 0; i < l0.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = mesh.V.row(l0[i]);
  b.patch_points.push_back(std::move(pts));
  b.patch_dp.push_back(Eigen::Vector3d::UnitZ());
  return b;
}

Level make_level(const FieldSurface& surface, IsoContour contour, double interval, const LayerBelow& below) {
  Level l;
  l.delta = contour.level;
  l.interval = interval;
  l.mean_thickness = mean_thickness(contour, interval, below);
  assign_components(contour, surface.edges, surface.delta);
  l.patches = group_patches(contour);
  l.contour = std::move(contour);
  return l;
}

std::vector<Level> compute_levels(const FieldSurface& s, const LayerBelow& base, const ContoursOptions& o) {
  std::vector<Level> levels;
  LayerBelow below = base;
  double delta = 0;
  Progress progress("contours", static_cast<long>(s.delta_max * 1000));
  if (!o.levels.empty()) {
    for (double level : o.levels) {
      levels.push_back(make_level(s, s.contour(level), level - delta, below));
      below = layer_below(levels.back().contour, levels.back().patches);
      delta = level;
    }
    return levels;
  }
  while (auto step = next_level(s, delta, below, o.choice)) {
    Level l = make_level(s, std::move(step->contour), step->interval, below);
    l.iterations = step->iterations;
    below = layer_below(l.contour, l.patches);
    delta = l.delta;
    levels.push_back(std::move(l));
    progress.update(static_cast<long>(delta * 1000));
  }
  return levels;
}

}  // namespace isolayer::contours
