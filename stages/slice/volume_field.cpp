#include "volume_field.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <queue>

#include "error.h"

namespace isolayer::slice {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
using Point2 = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;

// Per node whether it lies inside the part, by the winding number of the vertical ray
// through its column: the crossings of each column with the triangles below a node, +1 for a
// face whose normal points down (entering), -1 up. OpenVDB's own sign (a flood fill through
// the voxels the surface does not cross) filled slots up to two voxels wide: on
// tests/data/remesh/slot.off the 0.6 mm slot was inside at the 0.3 mm voxel, and the layers
// bridged it 0.3 mm outside the part. A column meets a triangle where its projection covers
// the column's point; each edge is tested by the same arithmetic from both of its triangles
// (its ends in lexicographic order), and a point on an edge's line belongs to the side a fixed
// perturbation (-ε, 1) would move it to, so that a ray through an edge or vertex meets exactly
// one of the triangles around it (a silhouette edge: both or neither, entering and leaving).
// The orientations are CGAL's exact predicates: on fin.off, whose end caps the field stage's
// remeshing leaves a hair off vertical, rounded ones lost a crossing and filled the columns
// on the fin's end face up to the top of the grid.
std::vector<std::uint8_t> inside_nodes(const TriangleMesh& part, const VolumeField& g) {
  // The triangles over each column (CSR), by their projected bounding boxes.
  const std::int64_t columns = g.nx * g.ny;
  std::vector<std::int64_t> offsets(std::size_t(columns + 1), 0), ids;
  auto column_range = [&](Eigen::Index f, std::int64_t lo[2], std::int64_t hi[2]) {
    for (int a = 0; a < 2; ++a) {
      double mn = std::numeric_limits<double>::infinity(), mx = -mn;
      for (int k = 0; k < 3; ++k) mn = std::min(mn, part.V(part.F(f, k), a)), mx = std::max(mx, part.V(part.F(f, k), a));
      // (a column more either side: a rounded quotient must not drop a triangle whose edge
      // runs through the column; the exact test below decides)
      lo[a] = std::max<std::int64_t>(0, std::int64_t(std::floor((mn - g.origin[a]) / g.h)));
      hi[a] = std::min<std::int64_t>((a ? g.ny : g.nx) - 1, std::int64_t(std::ceil((mx - g.origin[a]) / g.h)));
    }
  };
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
      ids.resize(std::size_t(offsets.back()));
    }
    std::vector<std::int64_t> fill(offsets.begin(), offsets.end() - 1);
    for (Eigen::Index f = 0; f < part.F.rows(); ++f) {
      std::int64_t lo[2], hi[2];
      column_range(f, lo, hi);
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
          const std::int64_t c = i + g.nx * j;
          if (pass == 0) ++offsets[std::size_t(c + 1)];
          else ids[std::size_t(fill[std::size_t(c)]++)] = f;
        }
    }
  }
  std::vector<std::uint8_t> inside(std::size_t(g.nx * g.ny * g.nz), 0);
  tbb::parallel_for(std::int64_t{0}, columns, [&](std::int64_t c) {
    const Point2 column(g.origin.x() + g.h * double(c % g.nx), g.origin.y() + g.h * double(c / g.nx));
    std::vector<std::pair<double, int>> crossings;  // (z, winding change)
    for (std::int64_t n = offsets[std::size_t(c)]; n < offsets[std::size_t(c + 1)]; ++n) {
      const Eigen::Index f = ids[std::size_t(n)];
      Eigen::Vector3d p[3];
      Point2 q[3];
      for (int k = 0; k < 3; ++k) p[k] = part.V.row(part.F(f, k)).transpose(), q[k] = Point2(p[k].x(), p[k].y());
      const CGAL::Orientation turn = CGAL::orientation(q[0], q[1], q[2]);
      if (turn == CGAL::COLLINEAR) continue;  // a vertical face: the ray runs along it
      bool covers = true;
      double w[3];
      for (int k = 0; k < 3 && covers; ++k) {
        // Edge k runs between q[k+1] and q[k+2], opposite q[k]; from its lexicographically
        // smaller end, so that both of its triangles ask the same question.
        const Point2& a0 = q[(k + 1) % 3];
        const Point2& b0 = q[(k + 2) % 3];
        const bool swap = CGAL::compare_xy(b0, a0) == CGAL::SMALLER;
        const Point2& a = swap ? b0 : a0;
        const Point2& b = swap ? a0 : b0;
        const CGAL::Orientation at = CGAL::orientation(a, b, column), side = CGAL::orientation(a, b, q[k]);
        covers = at != CGAL::COLLINEAR ? at == side : side == CGAL::LEFT_TURN;  // on the line: the side left of a -> b
        w[k] = std::abs((b.x() - a.x()) * (column.y() - a.y()) - (b.y() - a.y()) * (column.x() - a.x()));
      }
      if (!covers) continue;
      const double sum = w[0] + w[1] + w[2];
      const double z = sum > 0 ? (w[0] * p[0].z() + w[1] * p[1].z() + w[2] * p[2].z()) / sum : p[0].z();
      crossings.emplace_back(z, turn == CGAL::LEFT_TURN ? -1 : 1);  // an outward normal pointing up: leaving
    }
    std::sort(crossings.begin(), crossings.end());
    int winding = 0;
    std::size_t next = 0;
    for (std::int64_t k = 0; k < g.nz; ++k) {
      const double z = g.origin.z() + g.h * double(k);
      while (next < crossings.size() && crossings[next].first < z) winding += crossings[next++].second;
      inside[std::size_t(c + columns * k)] = winding > 0;
    }
  });
  return inside;
}

// The part's signed distance at every node: OpenVDB's unsigned distance, exact within `band`
// + 1 voxels of the surface, beyond it (band + 1) voxels; the sign from inside_nodes. Only
// the sign is used deeper inside: exact distances throughout the interior cost a fifth of the
// bunny's volume slice.
void signed_distance(const TriangleMesh& part, VolumeField& g, int band) {
  openvdb::initialize();
  auto xform = openvdb::math::Transform::createLinearTransform(g.h);
  xform->postTranslate(openvdb::Vec3d(g.origin.x(), g.origin.y(), g.origin.z()));
  std::vector<openvdb::Vec3s> points(static_cast<std::size_t>(part.V.rows()));
  for (Eigen::Index v = 0; v < part.V.rows(); ++v)
    points[std::size_t(v)] = openvdb::Vec3s(float(part.V(v, 0)), float(part.V(v, 1)), float(part.V(v, 2)));
  std::vector<openvdb::Vec3I> triangles(static_cast<std::size_t>(part.F.rows()));
  for (Eigen::Index f = 0; f < part.F.rows(); ++f)
    triangles[std::size_t(f)] = openvdb::Vec3I(unsigned(part.F(f, 0)), unsigned(part.F(f, 1)), unsigned(part.F(f, 2)));
  const std::vector<openvdb::Vec4I> quads;
  const auto grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xform, points, triangles, quads,
                                                                                     float(band + 1));
  const std::vector<std::uint8_t> inside = inside_nodes(part, g);
  g.sdf.assign(static_cast<std::size_t>(g.nx * g.ny * g.nz), kInf);
  const float surface = float(1e-5 * g.h);
  tbb::parallel_for(std::int64_t{0}, g.nz, [&](std::int64_t k) {
    auto acc = grid->getConstAccessor();
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const auto v = std::size_t(g.index(i, j, k));
        const float d = std::abs(acc.getValue(openvdb::Coord(int(i), int(j), int(k))));
        // A node on the surface (within float rounding of it) belongs to the closed solid, on
        // whichever side its ray fell: the zig-zag prism's nodes on the wall below a reflex
        // edge, left outside, moved the edge a voxel in (0.57 mm over the exact distance).
        g.sdf[v] = inside[v] || d <= surface ? -std::max(d, 1e-7f) : d;
      }
  });
}

// One axis's upwind difference at a node, D u ≈ α u - β: first order from the smaller known
// neighbour a1 (α = 1/h, β = a1/h), or second order where the neighbour beyond it is known
// and not larger, a2 <= a1 (α = 3/(2h), β = (4 a1 - a2)/(2h): the one-sided three-point
// difference). t = β/α is the value the axis alone would give minus h / α.
struct Upwind {
  double alpha = 0, beta = 0;
  double t() const { return beta / alpha; }
};

// The solution of Σ (α_i u - β_i)² = 1 over the axes (Sethian's second-order fast marching,
// "Level Set Methods and Fast Marching Methods", 1999, ch. 8): axes joined in order of t while
// the root lies above the next one's t. Where the discriminant is negative (second-order
// stencils that disagree, where fronts meet) it falls back to the first-order update of the
// same nearest neighbours, which always has a root.
double solve_upwind(std::vector<Upwind> axes, double h, const std::array<double, 3>& first) {
  std::sort(axes.begin(), axes.end(), [](const Upwind& x, const Upwind& y) { return x.t() < y.t(); });
  double A = 0, B = 0, C = -1, u = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < axes.size(); ++m) {
    A += axes[m].alpha * axes[m].alpha, B += axes[m].alpha * axes[m].beta, C += axes[m].beta * axes[m].beta;
    const double disc = B * B - A * C;
    if (disc < 0) break;
    u = (B + std::sqrt(disc)) / A;
    if (m + 1 == axes.size() || u <= axes[m + 1].t()) return u;
  }
  // The first-order update (Sethian 1996): the largest root of Σ (u - a_i)² = h² over the
  // axes with a_i < u.
  std::array<double, 3> a = first;
  std::sort(a.begin(), a.end());
  u = a[0] + h;
  if (u <= a[1]) return u;
  u = 0.5 * (a[0] + a[1] + std::sqrt(2 * h * h - (a[0] - a[1]) * (a[0] - a[1])));
  if (u <= a[2]) return u;
  const double s = a[0] + a[1] + a[2], q = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  return (s + std::sqrt(std::max(0.0, s * s - 3 * (q - h * h)))) / 3;
}

// The trilinear interpolant of `values` at p and its gradient, from the cell holding p; false
// where p is off the grid or a corner of the cell is not known.
bool trilinear(const VolumeField& g, const std::vector<float>& values, const Eigen::Vector3d& p, double& value,
               Eigen::Vector3d& grad) {
  const Eigen::Vector3d x = (p - g.origin) / g.h;
  const Eigen::Vector3d c = x.array().floor();
  if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= double(g.nx - 1) || c.y() >= double(g.ny - 1) || c.z() >= double(g.nz - 1))
    return false;
  const Eigen::Vector3d t = x - c;
  value = 0, grad.setZero();
  for (int corner = 0; corner < 8; ++corner) {
    const int d[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    const float f = values[std::size_t(g.index(std::int64_t(c.x()) + d[0], std::int64_t(c.y()) + d[1], std::int64_t(c.z()) + d[2]))];
    if (!std::isfinite(f)) return false;
    double w[3], dw[3];  // per axis: the weight and its derivative
    for (int a = 0; a < 3; ++a) w[a] = d[a] ? t[a] : 1 - t[a], dw[a] = (d[a] ? 1.0 : -1.0) / g.h;
    value += w[0] * w[1] * w[2] * f;
    grad += f * Eigen::Vector3d(dw[0] * w[1] * w[2], w[0] * dw[1] * w[2], w[0] * w[1] * dw[2]);
  }
  return true;
}

// The inside field linearized near q: from the cell holding q if its corners are all known,
// else from the nearest such cell within two cells of it (by the distance from q to the cell,
// ties by position in the scan), at that cell's point closest to q. False where there is none.
bool linearized_near(const VolumeField& g, const Eigen::Vector3d& q, Eigen::Vector3d& at, double& value, Eigen::Vector3d& grad) {
  if (trilinear(g, g.u, q, value, grad)) return at = q, true;
  const Eigen::Vector3d c = ((q - g.origin) / g.h).array().floor();
  double best = std::numeric_limits<double>::infinity();
  for (int dz = -2; dz <= 2; ++dz)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const Eigen::Vector3d lo = g.origin + g.h * (c + Eigen::Vector3d(dx, dy, dz));
        // A point of the cell a hair inside it, so that floor() finds this cell.
        const Eigen::Vector3d x = q.array().max(lo.array() + 1e-6 * g.h).min(lo.array() + (1 - 1e-6) * g.h).matrix();
        const double d = (x - q).squaredNorm();
        double v;
        Eigen::Vector3d dv;
        if (d < best && trilinear(g, g.u, x, v, dv)) best = d, at = x, value = v, grad = dv;
      }
  return std::isfinite(best);
}

// Extends u to the nodes outside the part within `band` of its surface, each independently
// from the inside field alone (computed before, so the order does not matter): from the node
// p, its closest surface point c = p - sdf ∇sdf, the point q 1.5 voxels inside along the
// normal, and u(p) = u(q) + ∇u(q) · (p - q), the inside field continued linearly along its own
// gradient (exact for a linear field; q moves to the nearest cell whose corners are all
// inside where q's is not, by an edge). Inside values are never changed. A distance computed
// through the band instead would run along the outside of the part (under a cap, from the
// stem) and bend the level sets where they meet the surface; and extrapolating node by node
// from nodes extrapolated before compounds the errors (40 mm off at 7 voxels out in a
// cylinder, where u = z exactly), which bends a level's chord from an inside vertex to one
// outside before it is clipped.
void extend_outside(VolumeField& g, float band) {
  std::vector<std::int64_t> outside;
  for (std::size_t v = 0; v < g.sdf.size(); ++v)
    if (g.sdf[v] >= 0 && g.sdf[v] <= band) outside.push_back(std::int64_t(v));
  std::vector<float> value(outside.size(), kInf);
  tbb::parallel_for(std::size_t{0}, outside.size(), [&](std::size_t n) {
    const std::int64_t v = outside[n];
    const Eigen::Vector3d p = g.position(v % g.nx, (v / g.nx) % g.ny, v / (g.nx * g.ny));
    double s, uq;
    Eigen::Vector3d normal, du, q;
    if (!trilinear(g, g.sdf, p, s, normal) || !(normal.norm() > 0)) return;
    if (!linearized_near(g, p - (double(g.sdf[std::size_t(v)]) + 1.5 * g.h) * normal.normalized(), q, uq, du)) return;
    value[n] = float(uq + du.dot(p - q));
  });
  for (std::size_t n = 0; n < outside.size(); ++n) g.u[std::size_t(outside[n])] = value[n];
}

}  // namespace

double VolumeField::interpolate(const std::vector<float>& values, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d x = (p - origin) / h;
  const Eigen::Vector3d c = x.array().floor();
  if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= double(nx - 1) || c.y() >= double(ny - 1) || c.z() >= double(nz - 1))
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d t = x - c;
  double sum = 0, weight = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    const float value = values[std::size_t(index(std::int64_t(c.x()) + dx, std::int64_t(c.y()) + dy, std::int64_t(c.z()) + dz))];
    if (!std::isfinite(value)) continue;
    const double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
    sum += w * value, weight += w;
  }
  return weight > 0 ? sum / weight : std::numeric_limits<double>::infinity();
}

std::optional<Eigen::Vector3d> VolumeField::gradient(const Eigen::Vector3d& p) const {
  const double at = sample(p);
  Eigen::Vector3d g;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(axis);
    const double plus = sample(p + step), minus = sample(p - step);
    if (std::isfinite(plus) && std::isfinite(minus)) g(axis) = (plus - minus) / (2 * h);
    else if (std::isfinite(plus) && std::isfinite(at)) g(axis) = (plus - at) / h;
    else if (std::isfinite(minus) && std::isfinite(at)) g(axis) = (at - minus) / h;
    else return std::nullopt;
  }
  return g;
}

VolumeField solve_volume_field(const TriangleMesh& part, double base_z, const VolumeFieldOptions& o) {
  VolumeField g;
  g.h = o.voxel;
  const int margin = o.outside_band + 1;
  const Eigen::RowVector3d lo = part.V.colwise().minCoeff(), hi = part.V.colwise().maxCoeff();
  // The lowest nodes lie half a voxel above the base plane, so that none sits on it.
  g.origin = Eigen::Vector3d(lo.x() - margin * g.h, lo.y() - margin * g.h, base_z + 0.5 * g.h);
  g.nx = std::int64_t(std::ceil((hi.x() - lo.x()) / g.h)) + 2 * margin + 1;
  g.ny = std::int64_t(std::ceil((hi.y() - lo.y()) / g.h)) + 2 * margin + 1;
  g.nz = std::int64_t(std::ceil((hi.z() - base_z) / g.h)) + margin + 1;
  signed_distance(part, g, o.outside_band);
  const std::size_t n = g.sdf.size();
  g.u.assign(n, kInf);
  std::vector<std::uint8_t> inside(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    inside[v] = g.sdf[v] < 0;
    g.inside_nodes += inside[v];
  }
  std::vector<std::uint8_t> known(n, 0);
  using Entry = std::pair<double, std::int64_t>;  // (value, node): equal values go by node index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const std::int64_t stride[3] = {1, g.nx, g.nx * g.ny};
  const std::int64_t size[3] = {g.nx, g.ny, g.nz};
  auto coordinate = [&](std::int64_t v, int axis) { return (v / stride[axis]) % size[axis]; };
  // Relaxes the unknown domain neighbours of a node that just became known.
  auto relax_neighbours = [&](std::int64_t v) {
    for (int axis = 0; axis < 3; ++axis)
      for (int side = -1; side <= 1; side += 2) {
        const std::int64_t c = coordinate(v, axis) + side;
        if (c < 0 || c >= size[axis]) continue;
        const std::int64_t w = v + side * stride[axis];
        // Paths stay inside: interior nodes are updated from interior nodes only.
        if (known[std::size_t(w)] || !inside[std::size_t(w)]) continue;
        // Per axis the smaller known neighbour (first order) and, where the node beyond it
        // on the same side is known too and not larger, the second-order stencil.
        std::array<double, 3> first;
        std::vector<Upwind> axes;
        for (int b = 0; b < 3; ++b) {
          first[std::size_t(b)] = std::numeric_limits<double>::infinity();
          int best_side = 0;
          for (int s = -1; s <= 1; s += 2) {
            const std::int64_t cb = coordinate(w, b) + s;
            if (cb < 0 || cb >= size[b]) continue;
            const std::size_t x = std::size_t(w + s * stride[b]);
            if (known[x] && double(g.u[x]) < first[std::size_t(b)]) first[std::size_t(b)] = g.u[x], best_side = s;
          }
          if (best_side == 0) continue;
          const double a1 = first[std::size_t(b)];
          Upwind axis{1 / g.h, a1 / g.h};
          if (o.second_order) {
            const std::int64_t c2 = coordinate(w, b) + 2 * best_side;
            if (c2 >= 0 && c2 < size[b]) {
              const std::size_t x2 = std::size_t(w + 2 * best_side * stride[b]);
              if (known[x2] && double(g.u[x2]) <= a1) axis = {1.5 / g.h, (4 * a1 - double(g.u[x2])) / (2 * g.h)};
            }
          }
          axes.push_back(axis);
        }
        const double value = solve_upwind(axes, g.h, first);
        if (value < g.u[std::size_t(w)]) {
          g.u[std::size_t(w)] = float(value);
          heap.emplace(double(float(value)), w);
        }
      }
  };
  // Seeds: the interior nodes of the lowest row, half a voxel above the base plane.
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i)
      if (const std::int64_t v = g.index(i, j, 0); inside[std::size_t(v)]) {
        g.u[std::size_t(v)] = float(0.5 * g.h);
        known[std::size_t(v)] = 1;
        ++g.seed_nodes;
      }
  if (g.seed_nodes == 0)
    throw InputError("the volume field has no interior voxel at the base (voxel " + std::to_string(g.h) +
                     " mm): the part is thinner than a voxel there; choose a smaller slice.volume_voxel_mm");
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i)
      if (known[std::size_t(g.index(i, j, 0))]) relax_neighbours(g.index(i, j, 0));
  while (!heap.empty()) {
    const auto [value, v] = heap.top();
    heap.pop();
    if (known[std::size_t(v)] || value != double(g.u[std::size_t(v)])) continue;  // stale entry
    known[std::size_t(v)] = 1;
    relax_neighbours(v);
  }
  for (std::size_t v = 0; v < n; ++v) g.unreached_nodes += inside[v] && !known[v];
  extend_outside(g, float(o.outside_band * g.h));
  if (o.rise != 0)
    for (std::int64_t k = 0; k < g.nz; ++k)
      for (std::int64_t j = 0; j < g.ny; ++j)
        for (std::int64_t i = 0; i < g.nx; ++i)
          if (float& u = g.u[std::size_t(g.index(i, j, k))]; std::isfinite(u))
            u = float(double(u) + o.rise * (g.position(i, j, k).z() - base_z));
  return g;
}

}  // namespace isolayer::slice
