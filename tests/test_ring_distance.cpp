// The path stage's in-layer distance from the boundary (rings.h) against analytic answers, on
// meshes whose extrinsic cotangent weights go negative (strongly obtuse triangles), and the
// rings' coverage check (ring_coverage.h) on the volume-layer patch where the distance failed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cotmatrix.h"
#include "error.h"
#include "intrinsic_delaunay.h"
#include "mesh_geometry.h"
#include "path.h"
#include "ring_coverage.h"
#include "rings.h"

using namespace isolayer;

namespace {

// A flat disk of radius R from concentric rings `dr` apart, ring i with about 2πr_i / ds
// vertices, consecutive rings offset by half a step and joined by walking both in angle.
// With dr << ds the triangles joining the rings are needles whose apex angle is ~2 atan(ds / 2dr).
TriangleMesh polar_disk(double R, double dr, double ds) {
  TriangleMesh m;
  std::vector<std::vector<int>> ring_ids;
  std::vector<Eigen::RowVector3d> v{{0, 0, 0}};
  ring_ids.push_back({0});
  const int rings = static_cast<int>(std::lround(R / dr));
  for (int i = 1; i <= rings; ++i) {
    const double r = R * i / rings;
    // Enough vertices that a chord's sag stays below dr/2 (else a ring's vertex would lie
    // outside the next ring's polygon and its triangles fold over).
    const int sag = static_cast<int>(std::ceil(M_PI / std::acos(1 - 0.5 * dr / r)));
    const int n = std::max({6, sag, static_cast<int>(std::lround(2 * M_PI * r / ds))});
    std::vector<int> ids;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * (k + 0.5 * (i % 2)) / n;
      ids.push_back(static_cast<int>(v.size()));
      v.emplace_back(r * std::cos(a), r * std::sin(a), 0);
    }
    ring_ids.push_back(ids);
  }
  std::vector<Eigen::RowVector3i> f;
  for (int i = 0; i + 1 < static_cast<int>(ring_ids.size()); ++i) {
    const auto &in = ring_ids[i], &out = ring_ids[i + 1];
    if (in.size() == 1) {
      for (std::size_t k = 0; k < out.size(); ++k) f.emplace_back(in[0], out[k], out[(k + 1) % out.size()]);
      continue;
    }
    // Merge the two rings by the angles of their vertices (both counter-clockwise).
    std::size_t a = 0, b = 0;
    std::vector<double> ain(in.size() + 1), aout(out.size() + 1);
    for (std::size_t k = 0; k <= in.size(); ++k) ain[k] = 2 * M_PI * (k + 0.5 * (i % 2)) / in.size();
    for (std::size_t k = 0; k <= out.size(); ++k) aout[k] = 2 * M_PI * (k + 0.5 * ((i + 1) % 2)) / out.size();
    while (a < in.size() || b < out.size()) {
      const bool advance_in = b == out.size() || (a < in.size() && ain[a + 1] < aout[b + 1]);
      if (advance_in) {
        f.emplace_back(in[a % in.size()], out[b % out.size()], in[(a + 1) % in.size()]);
        ++a;
      } else {
        f.emplace_back(in[a % in.size()], out[b % out.size()], out[(b + 1) % out.size()]);
        ++b;
      }
    }
  }
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i];
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i];
  return m;
}

// Whether every face of a flat mesh in z = 0 is counter-clockwise seen from +z (no fold).
bool counter_clockwise(const TriangleMesh& m) {
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if (!((b - a).cross(c - a).z() > 0)) return false;
  }
  return true;
}

// A flat square [0, a]² of n x n cells, each split along a diagonal.
TriangleMesh square(double a, int n) {
  TriangleMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << a * i / n, a * j / n, 0;
  m.F.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int p = j * (n + 1) + i;
      m.F.row(2 * (j * n + i)) << p, p + 1, p + n + 2;
      m.F.row(2 * (j * n + i) + 1) << p, p + n + 2, p + n + 1;
    }
  return m;
}

// The most negative extrinsic edge weight: -(cot α + cot β)/2 < 0 is K_ij > 0.
double largest_negative_weight(const TriangleMesh& m) {
  const Eigen::SparseMatrix<double> K = cotmatrix(m);
  double worst = 0;
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      if (it.row() != c) worst = std::max(worst, it.value());
  return worst;
}

HeatGeodesicsOptions extrinsic() {
  HeatGeodesicsOptions o;
  o.intrinsic_delaunay = false;
  return o;
}

TriangleMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<Eigen::RowVector3d> v;
  std::vector<Eigen::RowVector3i> f;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::RowVector3d p;
      s >> p(0) >> p(1) >> p(2);
      v.push_back(p);
    } else if (tag == "f") {
      Eigen::RowVector3i t;
      s >> t(0) >> t(1) >> t(2);
      f.push_back(t.array() - 1);
    }
  }
  TriangleMesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i];
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i];
  return m;
}

// Per ring point of level k >= 1, the distance to the nearest segment of the level k-1 rings.
std::vector<double> ring_spacings(const std::vector<path::Ring>& rings) {
  std::vector<double> out;
  for (const auto& r : rings) {
    if (r.level == 0) continue;
    for (const auto& p : r.points) {
      double best = INFINITY;
      for (const auto& q : rings) {
        if (q.level != r.level - 1) continue;
        for (std::size_t i = 0; i < q.points.size(); ++i) {
          const Eigen::Vector3d a = q.points[i], b = q.points[(i + 1) % q.points.size()];
          const double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-300), 0.0, 1.0);
          best = std::min(best, (p - (a + t * (b - a))).norm());
        }
      }
      out.push_back(best);
    }
  }
  return out;
}

double quantile(std::vector<double> x, double q) {
  std::sort(x.begin(), x.end());
  return x[static_cast<std::size_t>(q * static_cast<double>(x.size() - 1))];
}

}  // namespace

TEST(InLayerDistance, FlatDiskIsRMinusROnNeedleTriangles) {
  const double R = 20;
  const TriangleMesh m = polar_disk(R, 0.25, 2.0);
  ASSERT_TRUE(counter_clockwise(m));
  const std::vector<bool> boundary = boundary_vertices(m);
  // Apex angles ~152°: extrinsic edge weights down to -2.6 (the volume-layer patch: -2.8).
  ASSERT_GT(largest_negative_weight(m), 2.0);
  const auto errors = [&](const HeatGeodesicsOptions& o) {
    const Eigen::VectorXd d = path::boundary_distance(m, boundary, o);
    double max_err = 0, mean_err = 0;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
      const double e = std::abs(d(i) - (R - m.V.row(i).norm()));
      max_err = std::max(max_err, e);
      mean_err += e / static_cast<double>(m.V.rows());
    }
    return std::pair{max_err, mean_err};
  };
  // The mesh is a hard case: the mesh's own cotangent weights miss by 1.39 mm (measured).
  EXPECT_GT(errors(extrinsic()).first, 1.0);
  // Intrinsic Delaunay (the default): measured max 0.22, mean 0.034 mm (radial step 0.25 mm).
  const auto [max_err, mean_err] = errors({.intrinsic_delaunay = true});
  EXPECT_LT(max_err, 0.4) << "mm";
  EXPECT_LT(mean_err, 0.06) << "mm";
}

TEST(InLayerDistance, FlatSquareIsTheDistanceToTheNearestSide) {
  const double a = 20;
  const TriangleMesh m = square(a, 40);
  const std::vector<bool> boundary = boundary_vertices(m);
  const Eigen::VectorXd d = path::boundary_distance(m, boundary);
  double max_err = 0, mean_err = 0;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const double x = m.V(i, 0), y = m.V(i, 1);
    const double e = std::abs(d(i) - std::min({x, y, a - x, a - y}));
    max_err = std::max(max_err, e);
    mean_err += e / static_cast<double>(m.V.rows());
  }
  // Measured max 0.54 mm (on the diagonals, where the heat method rounds the ridge), mean 0.10,
  // at 0.5 mm cells: within 1.5 cells and a quarter cell.
  EXPECT_LT(max_err, 0.75) << "mm";
  EXPECT_LT(mean_err, 0.125) << "mm";
  EXPECT_EQ(d.minCoeff(), 0.0);
}

TEST(InLayerDistance, VolumeLayerPatchRingsAreOneStepOverApart) {
  const TriangleMesh m = read_obj(std::string(ISOLAYER_SOURCE_DIR) + "/tests/data/layers/bunny_volume_layer26.obj");
  const std::vector<bool> boundary = boundary_vertices(m);
  ASSERT_EQ(m.V.rows(), 3154);
  ASSERT_EQ(std::count(boundary.begin(), boundary.end(), true), 210);  // the slice stage's boundary flags
  const double s_d = 1.0;
  struct Figures {
    double q10, q50, q90, coverage;
  };
  const auto figures = [&](const HeatGeodesicsOptions& o) {
    const Eigen::VectorXd d = path::boundary_distance(m, boundary, o);
    const auto rings = path::rings(m, d, Points3::Zero(m.V.rows(), 3), {s_d, o});
    const std::vector<double> s = ring_spacings(rings);
    EXPECT_GT(s.size(), 1000u);
    return Figures{quantile(s, 0.1), quantile(s, 0.5), quantile(s, 0.9),
                   path::ring_coverage(m, boundary, rings, 3 * s_d).farthest};
  };
  // With the mesh's own weights the rings drift apart (measured: spacings 0.65 / 1.05 / 1.96 s_d
  // at 5 / 50 / 95 %, a vertex 2.0 mm from every ring), and the coverage check sees it.
  const Figures bad = figures(extrinsic());
  EXPECT_GT(bad.q90, 1.1 * s_d);
  EXPECT_GT(bad.coverage, 1.5 * s_d);  // the path stage's limit (plan_patch)
  // Intrinsic Delaunay: measured spacings 0.93 / 1.00 / 1.10 s_d at 5 / 50 / 95 %, farthest
  // vertex 0.87 mm from every ring.
  const Figures good = figures({.intrinsic_delaunay = true});
  EXPECT_GT(good.q10, 0.9 * s_d);
  EXPECT_LT(good.q90, 1.1 * s_d);
  EXPECT_NEAR(good.q50, s_d, 0.02 * s_d);
  EXPECT_LT(good.coverage, s_d);
}

TEST(InLayerDistance, IntrinsicDelaunayKeepsTheMetricAndMakesEveryWeightNonNegative) {
  const TriangleMesh m = polar_disk(10, 0.25, 2.0);
  ASSERT_TRUE(counter_clockwise(m));
  const IntrinsicTriangulation t = intrinsic_delaunay(m);
  EXPECT_GT(t.flips, 100);
  double area = 0, area0 = 0;
  for (Eigen::Index f = 0; f < t.F.rows(); ++f) area += intrinsic_area(t, f);
  const IntrinsicTriangulation t0 = intrinsic_triangulation(m);
  for (Eigen::Index f = 0; f < t0.F.rows(); ++f) area0 += intrinsic_area(t0, f);
  EXPECT_NEAR(area, area0, 1e-9 * area0);  // a flip re-triangulates a planar quad: the area stays
  // Boundary edges are not flipped (their one opposite angle may stay obtuse); every other
  // edge's weight -(cot α + cot β)/2 is non-positive in K, i.e. the cotangent weight non-negative.
  const Eigen::SparseMatrix<double> K = cotmatrix(t, m.V.rows());
  const std::vector<bool> boundary = boundary_vertices(m);
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      if (it.row() != c && !(boundary[static_cast<std::size_t>(c)] && boundary[static_cast<std::size_t>(it.row())])) {
        EXPECT_LE(it.value(), 1e-9) << "edge " << it.row() << "-" << c;
      }
  // A flat disk: every flipped edge is a straight segment, so its length is the distance between its ends.
  for (Eigen::Index f = 0; f < t.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(t.L(f, k), (m.V.row(t.F(f, (k + 1) % 3)) - m.V.row(t.F(f, (k + 2) % 3))).norm(), 1e-9);
}

// The path stage refuses the holed layer instead of printing it: InputError naming the layer,
// the patch and the position.
TEST(InLayerDistance, PlanPatchRefusesRingsThatLeaveAHole) {
  const TriangleMesh m = read_obj(std::string(ISOLAYER_SOURCE_DIR) + "/tests/data/layers/bunny_volume_layer26.obj");
  const std::vector<bool> boundary = boundary_vertices(m);
  Points3 support = m.V;
  support.col(2).array() -= 0.5;  // a layer 0.5 mm above the previous one
  path::LayerPatchView patch;
  patch.order = 26;
  patch.delta = 13.5;
  patch.index = 26;
  patch.mesh = &m;
  patch.on_boundary = &boundary;
  patch.support = &support;
  path::PathOptions o;
  path::PatchStatistics st;
  EXPECT_FALSE(path::plan_patch(patch, Eigen::Vector3d::Zero(), o, &st).empty());
  EXPECT_LT(st.ring_gap, 1.0);
  o.geodesics = extrinsic();
  try {
    (void)path::plan_patch(patch, Eigen::Vector3d::Zero(), o, &st);
    ADD_FAILURE() << "the holed patch was planned";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("layer 26"), std::string::npos) << what;
    EXPECT_NE(what.find("patch 26"), std::string::npos) << what;
    EXPECT_NE(what.find("hole at ("), std::string::npos) << what;
  }
}
