#include "level_choice.h"

#include <cmath>
#include <limits>

namespace isolayer::contours {

LayerBelow layer_below(const IsoContour& c, const std::vector<LayerPatch>& patches) {
  LayerBelow b;
  for (const auto& p : patches) {
    Eigen::Index rows = 0;
    for (int l : p.loops) rows += c.loops[static_cast<std::size_t>(l)].points.rows();
    Points3 pts(rows, 3);
    rows = 0;
    for (int l : p.loops) {
      const auto& q = c.loops[static_cast<std::size_t>(l)].points;
      pts.middleRows(rows, q.rows()) = q;
      rows += q.rows();
    }
    b.patch_points.push_back(std::move(pts));
    b.patch_dp.push_back(p.frame.dp);
  }
  return b;
}

namespace {
// d_p of the patch below whose boundary comes nearest to the loop's centroid.
Eigen::Vector3d supporting_direction(const ContourLoop& loop, const LayerBelow& below) {
  if (below.patch_dp.size() == 1) return below.patch_dp.front();
  const Eigen::RowVector3d c = loop.points.colwise().mean();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d dp = Eigen::Vector3d::UnitZ();
  for (std::size_t p = 0; p < below.patch_dp.size(); ++p) {
    const double d = (below.patch_points[p].rowwise() - c).rowwise().squaredNorm().minCoeff();
    if (d < best) {
      best = d;
      dp = below.patch_dp[p];
    }
  }
  return dp;
}
}  // namespace

double mean_thickness(const IsoContour& contour, double interval, const LayerBelow& below) {
  double sum = 0;
  long count = 0;
  for (const auto& loop : contour.loops) {
    const Eigen::Vector3d dp = supporting_direction(loop, below);
    for (Eigen::Index i = 0; i < loop.normals.rows(); ++i) {
      const double c = loop.normals.row(i).dot(dp);
      sum += interval * std::sqrt(std::max(0.0, 1.0 - c * c));  // Δδ · sin(acos(d_p · n_i))
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

std::optional<LevelStep> next_level(const FieldSurface& s, double delta, const LayerBelow& below,
                                    const LevelChoiceOptions& o) {
  const double target = o.target_thickness;
  double interval = target;  // Δδ0 = τ0
  double lo = 0, hi = std::numeric_limits<double>::infinity();  // brackets: τ̄ < τ0 at lo, > τ0 at hi
  std::optional<LevelStep> best;
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (delta + interval >= s.delta_max) {
      // Past the top: end here unless a lower interval already bracketed the target.
      if (!std::isfinite(hi) && !best) return std::nullopt;
      hi = std::min(hi, s.delta_max - delta);
      interval = 0.5 * (lo + hi);
      continue;
    }
    LevelStep step;
    step.level = delta + interval;
    step.interval = interval;
    step.contour = s.contour(step.level);
    step.mean_thickness = mean_thickness(step.contour, interval, below);
    step.iterations = it;
    const double error = std::abs(step.mean_thickness - target);
    if (!best || error < std::abs(best->mean_thickness - target)) best = step;
    if (error <= o.tolerance * target) break;
    if (step.mean_thickness < target)
      lo = std::max(lo, interval);
    else
      hi = std::min(hi, interval);
    // The paper's update Δδ ← Δδ · Δδ0 / τ̄, kept inside the bracket.
    double update = step.mean_thickness > 0 ? interval * target / step.mean_thickness : 4 * interval;
    update = std::min(update, 4 * interval);
    if (!(update > lo && update < hi)) update = std::isfinite(hi) ? 0.5 * (lo + hi) : 2 * std::max(lo, interval);
    interval = update;
  }
  if (best) best->iterations = std::min(best->iterations, o.max_iterations);
  return best;
}

}  // namespace isolayer::contours
