#include "printed_beads.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isolayer::path {

using Vec3 = Eigen::Vector3d;

namespace {

constexpr int kLeaf = 8;

// A unit vector normal to `axis`, across the path whose direction is `along` (any normal one
// where the path runs along the axis).
Vec3 across_of(const Vec3& along, const Vec3& axis) {
  Vec3 c = axis.cross(along);
  if (c.norm() < 1e-9) c = axis.unitOrthogonal();
  return c.normalized();
}

}  // namespace

void PrintedBeads::add(const Stroke& s, double width) {
  if (s.size() < 2) return;
  Tree t;
  double arc = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const Vec3 &p = s.positions[i - 1], &q = s.positions[i];
    const double length = (q - p).norm();
    if (length == 0) continue;
    const Vec3 along = (q - p) / length;
    const double arc0 = arc;
    arc += length;
    const double rho = 0.5 * std::min(s.thickness[i - 1], s.thickness[i]);
    if (!(rho > 0)) continue;
    // Along: no more than rho / sqrt 2 apart (both ends included); across: rows from one
    // edge's inner ball to the other's, as far apart at most. A point of the top between four
    // balls is then at most rho / 2 from the nearest centre's vertical, so the top dips at most
    // rho (1 - cos 30°) = 0.134 rho.
    const double spacing = rho / std::numbers::sqrt2;
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    const double inner = std::max(0.0, 0.5 * width - rho);
    const int rows = inner > 0 ? static_cast<int>(std::ceil(2 * inner / spacing)) + 1 : 1;
    for (int k = i == 1 ? 0 : 1; k <= n; ++k) {
      const double f = double(k) / n;
      const Vec3 axis = ((1 - f) * s.axes[i - 1].normalized() + f * s.axes[i].normalized()).normalized();
      const double tau = (1 - f) * s.thickness[i - 1] + f * s.thickness[i];
      const double r = 0.5 * tau;
      const Vec3 centre = (1 - f) * p + f * q - r * axis;
      const Vec3 across = across_of(along, axis);
      const double half = std::max(0.0, 0.5 * width - r);
      for (int j = 0; j < rows; ++j) {
        const double off = rows == 1 ? 0.0 : -half + 2 * half * j / (rows - 1);
        t.balls.push_back({centre + off * across, r, arc0 + f * length});
      }
      // The box's two top long edges, which the rows round off by (√2 - 1) r: where the axis
      // tilts across the path they are the bead's highest points (0.41 mm above the tip for a
      // 1 mm bead under an axis 57° from vertical on the demo's cap), and the verifier meets
      // them. A ball of radius r / √2 half a ball in from each holds the edge on its surface,
      // and bulges 0.21 r over the top and the side, short of the next ring's tip.
      if (0.5 * width > 0.5 * r)
        for (const double side : {-1.0, 1.0})
          t.balls.push_back({centre + 0.5 * r * axis + side * (0.5 * width - 0.5 * r) * across, r / std::numbers::sqrt2,
                             arc0 + f * length});
    }
  }
  if (t.balls.empty()) return;
  build(t, 0, static_cast<int>(t.balls.size()));
  trees_.push_back(std::move(t));
}

int PrintedBeads::build(Tree& t, int first, int count) {
  const int index = static_cast<int>(t.nodes.size());
  t.nodes.emplace_back();
  Eigen::AlignedBox3d box;
  double first_arc = std::numeric_limits<double>::infinity();
  for (int i = first; i < first + count; ++i) {
    const Ball& b = t.balls[std::size_t(i)];
    box.extend(b.centre - Vec3::Constant(b.radius));
    box.extend(b.centre + Vec3::Constant(b.radius));
    first_arc = std::min(first_arc, b.arc);
  }
  t.nodes[std::size_t(index)].box = box;
  t.nodes[std::size_t(index)].first_arc = first_arc;
  if (count <= kLeaf) {
    t.nodes[std::size_t(index)].first = first;
    t.nodes[std::size_t(index)].count = count;
    return index;
  }
  // Median split of the centres along the box's longest side (nth_element: deterministic for
  // a given input, ties broken by the comparison alone).
  int dim = 0;
  box.sizes().maxCoeff(&dim);
  const auto begin = t.balls.begin() + first, mid = begin + count / 2, end = begin + count;
  std::nth_element(begin, mid, end, [dim](const Ball& a, const Ball& b) { return a.centre[dim] < b.centre[dim]; });
  const int left = build(t, first, count / 2);
  const int right = build(t, first + count / 2, count - count / 2);
  t.nodes[std::size_t(index)].left = left;
  t.nodes[std::size_t(index)].right = right;
  return index;
}

bool PrintedBeads::any_within(const Vec3& c, double radius, double up_to) const {
  const double r2 = radius * radius;
  int stack[64];
  for (const Tree& t : trees_) {
    if (t.nodes.front().first_arc > up_to || t.nodes.front().box.squaredExteriorDistance(c) >= r2) continue;
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = t.nodes[std::size_t(stack[--top])];
      if (n.first_arc > up_to || n.box.squaredExteriorDistance(c) >= r2) continue;
      if (n.left < 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const Ball& b = t.balls[std::size_t(i)];
          if (b.arc > up_to) continue;
          const double d = radius + b.radius;
          if ((b.centre - c).squaredNorm() < d * d) return true;
        }
        continue;
      }
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return false;
}

std::size_t PrintedBeads::balls() const {
  std::size_t n = 0;
  for (const Tree& t : trees_) n += t.balls.size();
  return n;
}

}  // namespace isolayer::path
