// PrintedPart: the OpenVDB narrow band of the printed part (Section 2.3 thickness queries),
// checked against brute force over all triangles.
#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "mesh.h"
#include "printed_part.h"
#include "shapes.h"

namespace {

using isolayer::Faces;
using isolayer::Points3;
using isolayer::TriangleMesh;
using isolayer::Vertices;
using isolayer::part::PrintedPart;
using isolayer::part::PrintedPartOptions;
using isolayer::part::Thickness;
using Vec3 = Eigen::Vector3d;

struct Surface {
  TriangleMesh mesh;
  Points3 normals;  // per face, towards growth
};

// Face normals oriented so that their dot product with `up(centroid)` is positive.
Points3 oriented_normals(const TriangleMesh& m, const std::function<Vec3(const Vec3&)>& up) {
  Points3 n(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    Vec3 nf = (b - a).cross(c - a).normalized();
    if (nf.dot(up((a + b + c) / 3.0)) < 0) nf = -nf;
    n.row(f) = nf.transpose();
  }
  return n;
}

// z = f(x, y) over [x0, x1] x [y0, y1], nx x ny cells, two triangles per cell; normals +z.
Surface height_field(double x0, double x1, double y0, double y1, int nx, int ny,
                     const std::function<double(double, double)>& f) {
  Surface s;
  s.mesh = isolayer::test::height_field(x0, x1, y0, y1, nx, ny, f);
  s.normals = oriented_normals(s.mesh, [](const Vec3&) { return Vec3(0, 0, 1); });
  return s;
}

// Spherical cap: the part of the sphere (centre, radius) within horizontal distance rmax of
// the axis, as a polar grid; normals point away from the centre.
Surface spherical_cap(const Vec3& centre, double radius, double rmax, int rings, int segments) {
  Surface s;
  const double theta_max = std::asin(rmax / radius);
  s.mesh.V.resize(1 + rings * segments, 3);
  s.mesh.V.row(0) = (centre + Vec3(0, 0, radius)).transpose();
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const double th = theta_max * r / rings, ph = 2 * M_PI * k / segments;
      s.mesh.V.row(1 + (r - 1) * segments + k) =
          (centre + radius * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                  std::cos(th)))
              .transpose();
    }
  std::vector<Eigen::Vector3i> faces;
  for (int k = 0; k < segments; ++k) faces.emplace_back(0, 1 + k, 1 + (k + 1) % segments);
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const int a = 1 + (r - 1) * segments + k, b = 1 + (r - 1) * segments + (k + 1) % segments;
      const int c = a + segments, d = b + segments;
      faces.emplace_back(a, c, d);
      faces.emplace_back(a, d, b);
    }
  s.mesh.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) s.mesh.F.row(Eigen::Index(i)) = faces[i].transpose();
  s.normals = oriented_normals(s.mesh, [centre](const Vec3& p) { return Vec3(p - centre); });
  return s;
}

Surface flat_square() {  // 20 x 20 mm at z = 0, normal +Z
  Surface s;
  s.mesh.V.resize(4, 3);
  s.mesh.V << -10, -10, 0, 10, -10, 0, 10, 10, 0, -10, 10, 0;
  s.mesh.F.resize(2, 3);
  s.mesh.F << 0, 1, 2, 0, 2, 3;
  s.normals.resize(2, 3);
  s.normals << 0, 0, 1, 0, 0, 1;
  return s;
}

Surface concatenated(const Surface& a, const Surface& b) {
  Surface s;
  s.mesh.V.resize(a.mesh.V.rows() + b.mesh.V.rows(), 3);
  s.mesh.V << a.mesh.V, b.mesh.V;
  s.mesh.F.resize(a.mesh.F.rows() + b.mesh.F.rows(), 3);
  s.mesh.F << a.mesh.F, (b.mesh.F.array() + int(a.mesh.V.rows())).matrix();
  s.normals.resize(a.normals.rows() + b.normals.rows(), 3);
  s.normals << a.normals, b.normals;
  return s;
}

// ---- Brute force, written independently of the library's Ericson routine: project onto
// the plane, keep the projection if it lies inside, otherwise the nearest of the edges.
Vec3 bf_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

Vec3 bf_closest(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0) {
    const Vec3 q = p - n * ((p - a).dot(n) / n2);
    const double u = (b - q).cross(c - q).dot(n), v = (c - q).cross(a - q).dot(n),
                 w = (a - q).cross(b - q).dot(n);
    if (u >= 0 && v >= 0 && w >= 0) return q;
  }
  const Vec3 q1 = bf_segment(p, a, b), q2 = bf_segment(p, b, c), q3 = bf_segment(p, c, a);
  const double d1 = (p - q1).squaredNorm(), d2 = (p - q2).squaredNorm(),
               d3 = (p - q3).squaredNorm();
  if (d1 <= d2 && d1 <= d3) return q1;
  return d2 <= d3 ? q2 : q3;
}

struct Truth {
  double distance = std::numeric_limits<double>::infinity();
  int sign = 0;  // +1 / -1 when every triangle at the minimum distance agrees, else 0
};

class BruteForce {
 public:
  void add(const Surface& s) {
    for (Eigen::Index f = 0; f < s.mesh.F.rows(); ++f) {
      tris_.push_back({Vec3(s.mesh.V.row(s.mesh.F(f, 0))), Vec3(s.mesh.V.row(s.mesh.F(f, 1))),
                       Vec3(s.mesh.V.row(s.mesh.F(f, 2))), Vec3(s.normals.row(f))});
      const auto& t = tris_.back();
      boxes_.push_back({t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])});
    }
  }
  // Every triangle, except those whose bounding box is already farther than the best
  // distance so far (they cannot be at the minimum, nor tie with it).
  Truth query(const Vec3& p) const {
    std::vector<std::pair<double, double>> hits;  // (distance, signed dot)
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tris_.size(); ++i) {
      const auto& t = tris_[i];
      const Vec3 gap = (boxes_[i][0] - p).cwiseMax(p - boxes_[i][1]).cwiseMax(0.0);
      if (gap.norm() > best + 1e-9) continue;
      const Vec3 q = bf_closest(p, t[0], t[1], t[2]);
      const double d = (p - q).norm();
      if (d < best + 1e-12) {
        hits.push_back({d, (p - q).dot(t[3])});
        best = std::min(best, d);
      }
    }
    Truth r;
    r.distance = best;
    int s = 0;
    for (const auto& [d, dot] : hits) {
      if (d > best + 1e-12) continue;
      const int si = std::abs(dot) < 1e-12 ? 0 : (dot < 0 ? -1 : 1);
      if (si == 0 || (s != 0 && si != s)) return r;  // ambiguous: leave sign 0
      s = si;
    }
    r.sign = s;
    return r;
  }
  const std::vector<std::array<Vec3, 4>>& triangles() const { return tris_; }

 private:
  std::vector<std::array<Vec3, 4>> tris_;
  std::vector<std::array<Vec3, 2>> boxes_;
};

void add(PrintedPart& part, BruteForce* bf, const Surface& s) {
  part.add_surface(s.mesh, s.normals);
  if (bf) bf->add(s);
}

// The two-layer scene of the brute-force tests: a sinusoidal height field (3200 triangles)
// and, added later, a spherical cap above it (2880 triangles).
Surface layer_a() {
  return height_field(0, 30, 0, 30, 40, 40,
                      [](double x, double y) { return 0.8 * std::sin(x / 3) * std::cos(y / 4); });
}
Surface layer_b() { return spherical_cap(Vec3(15, 15, -6), 10, 7, 24, 60); }

// Points whose brute-force distance is below `band`: half uniform in the bounding box, half
// close to the surfaces (a random point of a random triangle, moved by up to 0.5 mm).
std::vector<Vec3> points_in_band(const BruteForce& bf, double band, int n, std::uint64_t seed,
                                 std::vector<Truth>* truths) {
  std::mt19937_64 rng(seed);
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& t : bf.triangles())
    for (int k = 0; k < 3; ++k) lo = lo.cwiseMin(t[k]), hi = hi.cwiseMax(t[k]);
  lo.array() -= band;
  hi.array() += band;
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<std::size_t> pick(0, bf.triangles().size() - 1);
  std::vector<Vec3> pts;
  while (int(pts.size()) < n) {
    Vec3 p;
    if (pts.size() % 2 == 0) {
      p = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    } else {
      const auto& t = bf.triangles()[pick(rng)];
      double r1 = u(rng), r2 = u(rng);
      if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
      const Vec3 dir = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      p = t[0] + r1 * (t[1] - t[0]) + r2 * (t[2] - t[0]) + 0.5 * u(rng) * dir;
    }
    const Truth tr = bf.query(p);
    if (tr.distance < band - 1e-6) {
      pts.push_back(p);
      truths->push_back(tr);
    }
  }
  return pts;
}

// ---- (1) flat layer ----

TEST(PrintedPart, FlatLayerExact) {
  const PrintedPartOptions opt;  // voxel 0.15, band 2.0
  PrintedPart part(opt);
  add(part, nullptr, flat_square());
  EXPECT_EQ(part.triangle_count(), 2u);
  for (const double h : {0.3, 0.7, 1.5, 0.01, 0.05, 1.99}) {
    for (const Vec3& xy : {Vec3(0, 0, 0), Vec3(0.031, -0.077, 0), Vec3(3.3, 4.1, 0)}) {
      const Vec3 p = xy + Vec3(0, 0, h);
      const Thickness t = part.exact_distance(p);
      EXPECT_FALSE(t.beyond_band) << h;
      EXPECT_NEAR(t.distance, h, 1e-9) << h;
    }
  }
  for (const double h : {-0.4, -0.02, -1.2}) {
    const Vec3 p(0.2, 0.1, h);
    const Thickness t = part.exact_distance(p);
    EXPECT_FALSE(t.beyond_band);
    EXPECT_NEAR(t.distance, h, 1e-9) << h;  // below the layer: negative
  }
  // Beside the square (closest point on its edge x = 10): exact to the edge.
  const Thickness side = part.exact_distance(Vec3(10.6, 0, 0.8));
  EXPECT_NEAR(side.distance, 1.0, 1e-9);
}

// ---- (2) curved layers against brute force ----

TEST(PrintedPart, CurvedLayersMatchBruteForce) {
  const PrintedPartOptions opt;
  PrintedPart part(opt);
  BruteForce bf;
  add(part, &bf, layer_a());
  add(part, &bf, layer_b());
  ASSERT_EQ(part.triangle_count(), bf.triangles().size());

  std::vector<Truth> truth;
  const auto pts = points_in_band(bf, opt.band, 2000, 12345, &truth);
  double max_exact_err = 0;
  int sign_checked = 0, sign_wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Thickness t = part.exact_distance(pts[i]);
    ASSERT_FALSE(t.beyond_band) << "point " << i << " at " << truth[i].distance;
    const double err = std::abs(std::abs(t.distance) - truth[i].distance);
    max_exact_err = std::max(max_exact_err, err);
    EXPECT_NEAR(std::abs(t.distance), truth[i].distance, 1e-9)
        << "point " << i << " (" << pts[i].transpose() << ")";
    if (truth[i].sign != 0) {
      ++sign_checked;
      if ((t.distance < 0 ? -1 : 1) != truth[i].sign) ++sign_wrong;
    }
  }
  EXPECT_EQ(sign_wrong, 0) << "of " << sign_checked;
  EXPECT_GT(sign_checked, 1900);
  std::cout << "[ stats    ] " << pts.size() << " points, " << part.triangle_count()
            << " triangles: max |exact - brute force| = " << max_exact_err
            << " mm; signs checked " << sign_checked << std::endl;
}

// Outside the band the per-surface trees answer: still exact, still signed, and the
// supporting point is a point of the nearest triangle at that distance.
TEST(PrintedPart, BeyondTheBandExactThroughTrees) {
  PrintedPartOptions opt;
  opt.voxel_size = 0.3;
  opt.band = 0.9;
  PrintedPart part(opt);
  PrintedPartOptions no_grid = opt;
  no_grid.use_grid = false;
  PrintedPart trees_only(no_grid);
  BruteForce bf;
  add(part, &bf, layer_a());
  add(part, &bf, layer_b());
  add(trees_only, nullptr, layer_a());
  add(trees_only, nullptr, layer_b());
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-10, 40), h(-8, 12);
  int beyond = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(u(rng), u(rng), h(rng));
    const Truth truth = bf.query(p);
    const Thickness t = part.exact_distance(p);
    ASSERT_TRUE(t.found);
    EXPECT_NEAR(std::abs(t.distance), truth.distance, 1e-9) << p.transpose();
    EXPECT_NEAR((t.closest - p).norm(), truth.distance, 1e-9) << p.transpose();
    if (truth.sign != 0) EXPECT_EQ(t.distance < 0 ? -1 : 1, truth.sign) << p.transpose();
    const Thickness by_trees = trees_only.exact_distance(p);
    EXPECT_NEAR(by_trees.distance, t.distance, 1e-12) << p.transpose();
    if (truth.distance > opt.band + 1e-6) {
      EXPECT_TRUE(t.beyond_band);
      ++beyond;
    }
  }
  EXPECT_GT(beyond, 200);
  PrintedPart empty(opt);
  EXPECT_FALSE(empty.exact_distance(Vec3(1, 2, 3)).found);
}

// The cap's pole is a fan of 60 slivers about 0.03 mm wide, much narrower than a voxel:
// the 27 voxel indices alone miss the closest sliver (errors up to 0.05 mm were measured);
// the descent over shared vertices finds it. Without shared vertices (an unwelded copy of
// the same cap) only the voxel indices are left, and the error stays within the bound
// documented in printed_part.cpp: sqrt(3) voxels, never below the truth.
TEST(PrintedPart, SliverFanAtPole) {
  const PrintedPartOptions opt;
  const Surface cap = layer_b();
  Surface unwelded;
  unwelded.mesh.V.resize(3 * cap.mesh.F.rows(), 3);
  unwelded.mesh.F.resize(cap.mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < cap.mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      unwelded.mesh.V.row(3 * f + k) = cap.mesh.V.row(cap.mesh.F(f, k));
      unwelded.mesh.F(f, k) = int(3 * f + k);
    }
  unwelded.normals = cap.normals;
  PrintedPart welded_part(opt), unwelded_part(opt);
  BruteForce bf;
  add(welded_part, &bf, cap);
  add(unwelded_part, nullptr, unwelded);

  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const Vec3 pole(15, 15, 4);
  double max_unwelded = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = pole + Vec3(u(rng), u(rng), u(rng));
    const double truth = bf.query(p).distance;
    const Thickness w = welded_part.exact_distance(p), uw = unwelded_part.exact_distance(p);
    ASSERT_FALSE(w.beyond_band);
    EXPECT_NEAR(std::abs(w.distance), truth, 1e-9) << p.transpose();
    const double excess = std::abs(uw.distance) - truth;
    EXPECT_GE(excess, -1e-9);
    EXPECT_LE(excess, std::sqrt(3.0) * opt.voxel_size);
    max_unwelded = std::max(max_unwelded, excess);
  }
  std::cout << "[ stats    ] pole fan: unwelded (no adjacency) max excess " << max_unwelded
            << " mm = " << max_unwelded / opt.voxel_size << " voxel" << std::endl;
}

// Triangles smaller than a voxel everywhere (0.1 mm cells, 0.15 mm voxels) on a rippled
// surface whose radius of curvature (down to about 0.2 mm) is smaller than most query
// distances: the distance over the surface has several local minima. A descent from the
// best voxel candidate only missed 12 of these 20000 points (by up to 0.0016 mm); the
// descents from every candidate must miss none.
TEST(PrintedPart, DenseRippledSurfaceMatchesBruteForce) {
  const PrintedPartOptions opt;
  PrintedPart part(opt);
  BruteForce bf;
  add(part, &bf, height_field(0, 10, 0, 10, 100, 100, [](double x, double y) {
        return 0.8 * std::sin(x / 3) * std::cos(y / 4) + 0.1 * std::sin(7 * x) * std::cos(5 * y);
      }));
  std::vector<Truth> truth;
  const auto pts = points_in_band(bf, opt.band, 20000, 31337, &truth);
  double max_err = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Thickness t = part.exact_distance(pts[i]);
    ASSERT_FALSE(t.beyond_band);
    max_err = std::max(max_err, std::abs(std::abs(t.distance) - truth[i].distance));
    EXPECT_NEAR(std::abs(t.distance), truth[i].distance, 1e-9) << pts[i].transpose();
    if (truth[i].sign != 0) {
      EXPECT_EQ(t.distance < 0 ? -1 : 1, truth[i].sign) << i;
    }
  }
  std::cout << "[ stats    ] dense rippled surface, " << part.triangle_count()
            << " triangles: max |exact - brute force| = " << max_err << " mm" << std::endl;
}

// ---- (3) beyond the band ----

TEST(PrintedPart, BeyondBand) {
  const PrintedPartOptions opt;
  {
    PrintedPart empty(opt);
    const Thickness t = empty.exact_distance(Vec3(0, 0, 0));
    EXPECT_TRUE(t.beyond_band);
    EXPECT_EQ(t.distance, opt.band);
    EXPECT_EQ(empty.triangle_count(), 0u);
  }
  PrintedPart part(opt);
  add(part, nullptr, flat_square());
  // Beyond the requested band (2.05 lies inside the grid's band of ceil(2.0 / 0.15) = 14
  // voxels = 2.1 mm, but beyond 2.0) the per-surface trees answer, exactly and signed.
  const double far_corner = std::hypot(1e6 - 10, 7.0);
  for (const auto& [p, d] : std::vector<std::pair<Vec3, double>>{
           {Vec3(0, 0, 2.05), 2.05}, {Vec3(0, 0, 2.5), 2.5}, {Vec3(0, 0, -3), -3},
           {Vec3(0, 0, 40), 40}, {Vec3(100, 100, 0), std::sqrt(2.0) * 90}, {Vec3(12.5, 0, 0), 2.5},
           {Vec3(-1e6, 3, 7), far_corner}}) {
    const Thickness t = part.exact_distance(p);
    EXPECT_TRUE(t.beyond_band) << p.transpose();
    EXPECT_TRUE(t.found);
    EXPECT_NEAR(t.distance, d, 1e-9 * std::max(1.0, std::abs(d))) << p.transpose();
  }
  // Just inside.
  const Thickness in = part.exact_distance(Vec3(0, 0, 1.95));
  EXPECT_FALSE(in.beyond_band);
  EXPECT_NEAR(in.distance, 1.95, 1e-9);
  // Non-finite queries are refused, not answered.
  EXPECT_THROW(part.exact_distance(Vec3(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_TRUE(part.exact_distance(Vec3(1e300, 0, 0)).beyond_band);  // not addressable in the grid
  EXPECT_THROW(part.exact_distance(Vec3(0, 0, INFINITY)), std::invalid_argument);
}

// ---- (4) incremental adding ----

TEST(PrintedPart, IncrementalEqualsUnion) {
  const PrintedPartOptions opt;
  const Surface a = layer_a(), b = layer_b();
  PrintedPart inc(opt);
  BruteForce bf;
  add(inc, &bf, a);
  add(inc, &bf, b);
  PrintedPart once(opt);
  add(once, nullptr, concatenated(a, b));
  ASSERT_EQ(inc.triangle_count(), once.triangle_count());

  std::vector<Truth> truth;
  const auto pts = points_in_band(bf, opt.band, 1000, 777, &truth);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Thickness ti = inc.exact_distance(pts[i]), to = once.exact_distance(pts[i]);
    ASSERT_FALSE(ti.beyond_band);
    EXPECT_NEAR(std::abs(ti.distance), truth[i].distance, 1e-9) << i;
    EXPECT_NEAR(ti.distance, to.distance, 1e-12) << i;
    EXPECT_LT((ti.closest - to.closest).norm(), 1e-12) << i;
  }
}

// ---- (5) determinism ----

TEST(PrintedPart, DeterministicForAnyThreadCount) {
  const PrintedPartOptions opt;
  const Surface a = layer_a(), b = layer_b();
  auto build = [&](PrintedPart& p) {
    p.add_surface(a.mesh, a.normals);
    p.add_surface(b.mesh, b.normals);
  };
  PrintedPart serial(opt), parallel1(opt), parallel2(opt);
  tbb::task_arena one(1);
  one.execute([&] { build(serial); });
  build(parallel1);
  build(parallel2);

  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ux(-2, 32), uz(-3, 6);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(ux(rng), ux(rng), uz(rng));
    const Thickness s = serial.exact_distance(p), p1 = parallel1.exact_distance(p),
                    p2 = parallel2.exact_distance(p);
    ASSERT_EQ(s.distance, p1.distance) << p.transpose();  // bitwise equal
    ASSERT_EQ(s.beyond_band, p1.beyond_band);
    ASSERT_EQ(p1.distance, p2.distance);
    ASSERT_EQ(p1.beyond_band, p2.beyond_band);
    ASSERT_EQ(s.closest, p1.closest);
    ASSERT_EQ(p1.closest, p2.closest);
    inside += !s.beyond_band;
  }
  EXPECT_GT(inside, 5000);

  // Queries are const and may run concurrently: the same answers from a parallel loop.
  std::vector<Vec3> pts(20000);
  for (auto& p : pts) p = Vec3(ux(rng), ux(rng), uz(rng));
  std::vector<double> exact(pts.size());
  tbb::parallel_for(std::size_t(0), pts.size(), [&](std::size_t i) {
    exact[i] = parallel1.exact_distance(pts[i]).distance;
  });
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(exact[i], serial.exact_distance(pts[i]).distance);
  }
}

}  // namespace
