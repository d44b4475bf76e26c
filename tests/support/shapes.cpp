#include "shapes.h"

#include <array>
#include <cmath>
#include <numbers>

#include "mesh_geometry.h"

namespace isolayer::test {

TriangleMesh revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
  // Vertex ids: a pole has one vertex, any other profile point a ring of `segments`.
  std::vector<std::vector<int>> ids(profile.size());
  std::vector<Eigen::RowVector3d> points;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto [r, z] = profile[i];
    const int count = r == 0 ? 1 : segments;
    for (int k = 0; k < count; ++k) {
      const double a = 2 * std::numbers::pi * k / segments;
      ids[i].push_back(static_cast<int>(points.size()));
      points.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  std::vector<Eigen::RowVector3i> faces;
  const auto id = [&](std::size_t i, int k) { return ids[i].size() == 1 ? ids[i][0] : ids[i][k % segments]; };
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const std::size_t j = (i + 1) % profile.size();
    for (int k = 0; k < segments; ++k) {
      // Quad (i,k) (j,k) (j,k+1) (i,k+1); travelling along the profile with the solid on
      // the left in (r, z) and turning counter-clockwise about z gives outward faces.
      const int a = id(i, k), b = id(j, k), c = id(j, k + 1), d = id(i, k + 1);
      if (a != b && b != c && a != c) faces.emplace_back(a, c, b);
      if (a != c && c != d && a != d) faces.emplace_back(a, d, c);
    }
  }
  TriangleMesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = points[i];
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) m.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  if (enclosed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));  // either profile direction gives outward faces
  return m;
}

namespace {
// Profile points from (r0, 0) to (r1, h) in `rings` steps.
void line(std::vector<std::pair<double, double>>& p, double r0, double z0, double r1, double z1, int steps,
          bool include_end) {
  for (int i = 0; i < steps + (include_end ? 1 : 0); ++i) {
    const double t = static_cast<double>(i) / steps;
    p.emplace_back(r0 + t * (r1 - r0), z0 + t * (z1 - z0));
  }
}
// Rings of a flat disk from the axis out to radius r at height z, about `spacing` apart.
// Outward it stops short of the rim (the wall starts there); inward it ends on the axis.
void disk(std::vector<std::pair<double, double>>& p, double r, double z, bool outward, int steps) {
  for (int i = 0; i < steps + (outward ? 0 : 1); ++i) {
    const double t = static_cast<double>(i) / steps;
    p.emplace_back(outward ? t * r : r * (1 - t), z);
  }
}
}  // namespace

TriangleMesh frustum(double r0, double r1, double h, int segments, int rings) {
  std::vector<std::pair<double, double>> p;
  const int disk_steps = std::max(2, rings / 4);
  disk(p, r0, 0, true, disk_steps);           // bottom, axis -> rim
  line(p, r0, 0, r1, h, rings, false);        // wall, up
  disk(p, r1, h, false, disk_steps);          // top, rim -> axis
  return revolve(p, segments);
}

TriangleMesh cylinder(double r, double h, int segments, int rings) { return frustum(r, r, h, segments, rings); }

TriangleMesh sliver_cylinder(double r, double h, int segments) {
  std::vector<std::pair<double, double>> p = {{0, h}, {r, h}, {r, 0}, {0, 0}};
  return revolve(p, segments);
}

TriangleMesh hemisphere(double r, int segments, int rings) {
  std::vector<std::pair<double, double>> p;
  for (int i = 0; i < rings; ++i) {  // from the pole down to the rim
    const double a = std::numbers::pi / 2 * i / rings;
    p.emplace_back(r * std::sin(a), r * std::cos(a));
  }
  const int across = std::max(2, rings / 2);
  for (int i = 0; i <= across; ++i) p.emplace_back(r * (1 - static_cast<double>(i) / across), 0);  // rim to axis
  return revolve(p, segments);
}

TriangleMesh tube(double r_in, double r_out, double h, int segments, int rings) {
  std::vector<std::pair<double, double>> p;
  const int across = std::max(2, rings / 4);
  line(p, r_in, 0, r_out, 0, across, false);  // bottom annulus
  line(p, r_out, 0, r_out, h, rings, false);  // outer wall up
  line(p, r_out, h, r_in, h, across, false);  // top annulus
  line(p, r_in, h, r_in, 0, rings, false);    // inner wall down
  return revolve(p, segments);
}

TriangleMesh height_field(double x0, double x1, double y0, double y1, int nx, int ny,
                          const std::function<double(double, double)>& f) {
  TriangleMesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
      m.V.row(j * (nx + 1) + i) << x, y, f(x, y);
    }
  m.F.resize(2 * nx * ny, 3);
  int k = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v00 = j * (nx + 1) + i, v10 = v00 + 1, v01 = v00 + nx + 1, v11 = v01 + 1;
      m.F.row(k++) << v00, v10, v11;
      m.F.row(k++) << v00, v11, v01;
    }
  return m;
}

TriangleMesh disk(double r, int rings) {
  std::vector<Eigen::Vector3d> v{Eigen::Vector3d::Zero()};
  std::vector<std::array<int, 3>> f;
  int previous = 0;  // first vertex of ring i - 1
  for (int i = 1; i <= rings; ++i) {
    const int start = static_cast<int>(v.size()), n = 6 * i, m = i == 1 ? 1 : 6 * (i - 1);
    for (int j = 0; j < n; ++j) {
      const double a = 2 * M_PI * j / n;
      v.emplace_back(r * i / rings * std::cos(a), r * i / rings * std::sin(a), 0);
    }
    // Zip ring i - 1 (m points) and ring i (n points) by angle.
    int a = 0, b = 0;
    while (a < (i == 1 ? 0 : m) || b < n) {
      const double ta = i == 1 ? 1e9 : double(a + 1) / m, tb = double(b + 1) / n;
      const int pa = previous + a % m, pb = start + b % n;
      if (tb <= ta) {
        f.push_back({pa, pb, start + (b + 1) % n});
        ++b;
      } else {
        f.push_back({pa, start + b % n, previous + (a + 1) % m});
        ++a;
      }
    }
    previous = start;
  }
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  mesh.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) mesh.F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return mesh;
}

TriangleMesh box(double x0, double y0, double z0, double x1, double y1, double z1) {
  TriangleMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1 ? x1 : x0), (i & 2 ? y1 : y0), (i & 4 ? z1 : z0);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z0
      4, 5, 6, 5, 7, 6,     // z1
      0, 1, 4, 1, 5, 4,     // y0
      2, 6, 3, 3, 6, 7,     // y1
      0, 4, 2, 2, 4, 6,     // x0
      1, 3, 5, 3, 7, 5;     // x1
  return m;
}

TriangleMesh combined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

}  // namespace isolayer::test
