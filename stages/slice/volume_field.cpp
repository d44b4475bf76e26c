#include "volume_field.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>

#include "error.h"

namespace isolayer::slice {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The part's signed distance at every node (OpenVDB: exact within the outer band, the whole
// interior filled with its distances, background beyond the band).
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
  const auto grid = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xform, points, triangles, quads, float(band + 1), std::numeric_limits<float>::max());
  g.sdf.assign(static_cast<std::size_t>(g.nx * g.ny * g.nz), kInf);
  tbb::parallel_for(std::int64_t{0}, g.nz, [&](std::int64_t k) {
    auto acc = grid->getConstAccessor();
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i)
        g.sdf[std::size_t(g.index(i, j, k))] = acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
  });
}

// The first-order upwind solution of |∇u| = 1 at a node from the smallest known neighbour
// value along each axis (+inf where an axis has none): the largest root of
// Σ (u - a_i)² = h² over the axes with a_i < u.
double upwind(std::array<double, 3> a, double h) {
  std::sort(a.begin(), a.end());
  double u = a[0] + h;
  if (u <= a[1]) return u;
  u = 0.5 * (a[0] + a[1] + std::sqrt(2 * h * h - (a[0] - a[1]) * (a[0] - a[1])));
  if (u <= a[2]) return u;
  const double s = a[0] + a[1] + a[2], q = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  return (s + std::sqrt(std::max(0.0, s * s - 3 * (q - h * h)))) / 3;
}


// Extends u to the nodes outside the part within `band` of its surface, nearest the surface
// first (ties by node index), each by linear extrapolation of the known values along the grid
// axes towards it (2 u(n) - u(n'), n the known neighbour and n' the node beyond it; u(n) where
// n' is unknown), averaged over the axes. Inside values are never changed, and the extension
// continues the inside field's gradient: a distance computed through the band instead would
// run along the outside of the part (under a cap, from the stem) and bend the level sets where
// they meet the surface.
void extend_outside(VolumeField& g, std::vector<std::uint8_t>& known, float band) {
  std::vector<std::pair<float, std::int64_t>> order;
  for (std::size_t v = 0; v < g.sdf.size(); ++v)
    if (g.sdf[v] >= 0 && g.sdf[v] <= band) order.emplace_back(g.sdf[v], std::int64_t(v));
  std::sort(order.begin(), order.end());
  const std::int64_t stride[3] = {1, g.nx, g.nx * g.ny};
  const std::int64_t size[3] = {g.nx, g.ny, g.nz};
  for (const auto& [sdf, v] : order) {
    double sum = 0;
    int count = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const std::int64_t c = (v / stride[axis]) % size[axis];
      for (int side = -1; side <= 1; side += 2) {
        if (c + side < 0 || c + side >= size[axis]) continue;
        const std::size_t w = std::size_t(v + side * stride[axis]);
        if (!known[w]) continue;
        const bool beyond = c + 2 * side >= 0 && c + 2 * side < size[axis] && known[std::size_t(v + 2 * side * stride[axis])];
        sum += beyond ? 2.0 * g.u[w] - g.u[std::size_t(v + 2 * side * stride[axis])] : double(g.u[w]);
        ++count;
      }
    }
    if (count == 0) continue;
    g.u[std::size_t(v)] = float(sum / count);
    known[std::size_t(v)] = 1;
  }
}

}  // namespace

double VolumeField::sample(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d x = (p - origin) / h;
  const Eigen::Vector3d c = x.array().floor();
  if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= double(nx - 1) || c.y() >= double(ny - 1) || c.z() >= double(nz - 1))
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d t = x - c;
  double sum = 0, weight = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    const float value = u[std::size_t(index(std::int64_t(c.x()) + dx, std::int64_t(c.y()) + dy, std::int64_t(c.z()) + dz))];
    if (!std::isfinite(value)) continue;
    const double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
    sum += w * value, weight += w;
  }
  return weight > 0 ? sum / weight : std::numeric_limits<double>::infinity();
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
        std::array<double, 3> a;
        for (int b = 0; b < 3; ++b) {
          a[std::size_t(b)] = std::numeric_limits<double>::infinity();
          for (int s = -1; s <= 1; s += 2) {
            const std::int64_t cb = coordinate(w, b) + s;
            if (cb < 0 || cb >= size[b]) continue;
            const std::size_t x = std::size_t(w + s * stride[b]);
            if (known[x]) a[std::size_t(b)] = std::min(a[std::size_t(b)], double(g.u[x]));
          }
        }
        const double value = upwind(a, g.h);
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
  extend_outside(g, known, float(o.outside_band * g.h));
  return g;
}

}  // namespace isolayer::slice
