#include "patches.h"

#include <algorithm>
#include <map>

namespace isolayer::contours {

double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % n];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

namespace {

Points3 stacked_points(const IsoContour& c, const std::vector<int>& loops) {
  Eigen::Index rows = 0;
  for (int l : loops) rows += c.loops[static_cast<std::size_t>(l)].points.rows();
  Points3 all(rows, 3);
  Eigen::Index r = 0;
  for (int l : loops) {
    const auto& p = c.loops[static_cast<std::size_t>(l)].points;
    all.middleRows(r, p.rows()) = p;
    r += p.rows();
  }
  return all;
}

std::vector<Eigen::Vector2d> projected(const ContourLoop& loop, const PrincipalFrame& f) {
  std::vector<Eigen::Vector2d> p;
  p.reserve(static_cast<std::size_t>(loop.points.rows()));
  for (Eigen::Index i = 0; i < loop.points.rows(); ++i) p.push_back(f.project(loop.points.row(i).transpose()));
  return p;
}

// Splits one group of loops (same components above and below) into patches.
void split_group(const IsoContour& c, const std::vector<int>& group, std::vector<LayerPatch>& out) {
  PrincipalFrame frame = principal_frame(stacked_points(c, group));
  std::vector<std::vector<Eigen::Vector2d>> poly;
  std::vector<double> area;
  for (int l : group) {
    poly.push_back(projected(c.loops[static_cast<std::size_t>(l)], frame));
    area.push_back(signed_area(poly.back()));
  }
  const std::size_t n = group.size();
  // parent[i]: the innermost loop containing loop i (its containers nest, so the one with
  // the smallest |area| is innermost); -1 when none does.
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || std::abs(area[j]) <= std::abs(area[i]) || !inside(poly[j], poly[i].front())) continue;
      if (parent[i] < 0 || std::abs(area[j]) < std::abs(area[static_cast<std::size_t>(parent[i])])) parent[i] = static_cast<int>(j);
    }
  // Containers before what they contain: a loop is a hole when its innermost container is
  // an outer loop of opposite winding; otherwise (no container, or inside a hole: an island)
  // it starts a patch of its own.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(area[a]) > std::abs(area[b]); });
  std::vector<int> patch_of(n, -1);
  std::vector<bool> hole(n, false);
  for (std::size_t i : order) {
    const int p = parent[i];
    if (p >= 0 && !hole[static_cast<std::size_t>(p)] && (area[i] > 0) != (area[static_cast<std::size_t>(p)] > 0)) {
      hole[i] = true;
      out[static_cast<std::size_t>(patch_of[static_cast<std::size_t>(p)])].loops.push_back(group[i]);
    } else {
      patch_of[i] = static_cast<int>(out.size());
      out.push_back({{group[i]}, {}});
    }
  }
}

}  // namespace

std::vector<LayerPatch> group_patches(const IsoContour& c) {
  std::map<std::pair<int, int>, std::vector<int>> groups;  // (above, below) -> loops
  for (std::size_t l = 0; l < c.loops.size(); ++l)
    groups[{c.loops[l].above_component, c.loops[l].below_component}].push_back(static_cast<int>(l));
  std::vector<LayerPatch> patches;
  for (const auto& [key, loops] : groups) split_group(c, loops, patches);
  for (auto& p : patches) {
    p.frame = principal_frame(stacked_points(c, p.loops));
    const auto outer = projected(c.loops[static_cast<std::size_t>(p.loops.front())], p.frame);
    if (signed_area(outer) < 0) p.frame.flip();
  }
  std::sort(patches.begin(), patches.end(), [](const LayerPatch& a, const LayerPatch& b) { return a.loops.front() < b.loops.front(); });
  return patches;
}

}  // namespace isolayer::contours
