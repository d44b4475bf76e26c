// δ* against analytic answers (Section 2.1, Eq. 2): on a cylinder it is the height, on a
// cone frustum the slant distance, on a hemisphere the meridian arc length.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "field.h"
#include "heat_geodesics.h"
#include "shapes.h"

using namespace isolayer;

namespace {

struct FieldError {
  double max_abs = 0, mean_abs = 0;
  int count = 0;
};

// Compares δ* with `truth` on the vertices `where` selects.
FieldError compare(const field::FieldResult& f, const std::function<double(const Eigen::RowVector3d&)>& truth,
                   const std::function<bool(const Eigen::RowVector3d&)>& where) {
  FieldError e;
  for (Eigen::Index i = 0; i < f.mesh.V.rows(); ++i) {
    const Eigen::RowVector3d p = f.mesh.V.row(i);
    if (!where(p)) continue;
    const double d = std::abs(f.delta(i) - truth(p));
    e.max_abs = std::max(e.max_abs, d);
    e.mean_abs += d;
    ++e.count;
  }
  if (e.count) e.mean_abs /= e.count;
  return e;
}

field::FieldResult field_of(const TriangleMesh& m, field::FieldMethod method, field::RemeshMode remesh,
                            double edge = 1.0) {
  field::FieldOptions o;
  o.method = method;
  o.remesh = remesh;
  o.remesh_options.target_edge = edge;
  return field::compute_field(m, o, "test");
}

double radius(const Eigen::RowVector3d& p) { return std::hypot(p(0), p(1)); }

}  // namespace

TEST(HeatGeodesics, CylinderWallIsItsHeight) {
  const TriangleMesh m = test::cylinder(10, 30, 96, 60);
  const auto f = field_of(m, field::FieldMethod::Heat, field::RemeshMode::Never);
  const auto wall = [](const Eigen::RowVector3d& p) { return radius(p) > 9.99 && p(2) < 29.99; };
  const FieldError e = compare(f, [](const Eigen::RowVector3d& p) { return p(2); }, wall);
  ASSERT_GT(e.count, 1000);
  EXPECT_LT(e.max_abs, 0.05 * 1.0) << "max error on the wall, mm";  // a twentieth of the 0.5 mm edge
  EXPECT_LT(e.mean_abs, 0.02);
  // Exactly zero on the base, nowhere negative beyond rounding.
  for (Eigen::Index i = 0; i < f.mesh.V.rows(); ++i) {
    if (f.mesh.V(i, 2) == 0.0) EXPECT_EQ(f.delta(i), 0.0);
    EXPECT_GT(f.delta(i), -1e-9);
  }
}

TEST(HeatGeodesics, FrustumWallIsTheSlantDistance) {
  const double r0 = 15, r1 = 5, h = 20;
  const double slant = std::hypot(r0 - r1, h) / h;  // slant length per unit height
  const auto f = field_of(test::frustum(r0, r1, h, 128, 60), field::FieldMethod::Heat, field::RemeshMode::Never);
  const auto wall = [&](const Eigen::RowVector3d& p) {
    return p(2) > 0 && p(2) < h - 1e-6 && std::abs(radius(p) - (r0 + (r1 - r0) * p(2) / h)) < 1e-6;
  };
  const FieldError e = compare(f, [&](const Eigen::RowVector3d& p) { return p(2) * slant; }, wall);
  ASSERT_GT(e.count, 1000);
  EXPECT_LT(e.max_abs, 0.15);
  EXPECT_LT(e.mean_abs, 0.05);
}

TEST(HeatGeodesics, HemisphereIsTheMeridianArc) {
  const double r = 20;
  const auto f = field_of(test::hemisphere(r, 128, 64), field::FieldMethod::Heat, field::RemeshMode::Never);
  const auto dome = [&](const Eigen::RowVector3d& p) { return p(2) > 0; };
  const FieldError e = compare(f, [&](const Eigen::RowVector3d& p) { return r * std::asin(std::min(1.0, p(2) / r)); }, dome);
  ASSERT_GT(e.count, 1000);
  EXPECT_LT(e.max_abs / (r * M_PI / 2), 0.01) << "relative to the pole's distance";
  EXPECT_LT(e.mean_abs, 0.1);
}

TEST(HeatGeodesics, ExactMethodMatchesTheAnalyticAnswer) {
  const auto f = field_of(test::frustum(12, 6, 15, 48, 20), field::FieldMethod::Exact, field::RemeshMode::Never);
  const double slant = std::hypot(6.0, 15.0) / 15.0;
  const auto wall = [&](const Eigen::RowVector3d& p) {
    return p(2) > 0 && p(2) < 15 - 1e-6 && std::abs(radius(p) - (12 - 6 * p(2) / 15)) < 1e-6;
  };
  const FieldError e = compare(f, [&](const Eigen::RowVector3d& p) { return p(2) * slant; }, wall);
  ASSERT_GT(e.count, 100);
  EXPECT_LT(e.max_abs, 1e-6);  // on a developable wall the polyhedral geodesic is the straight generator
}

TEST(HeatGeodesics, SliverCylinderIsAsAccurateAfterRemeshingAsACleanMesh) {
  // Full-height slivers (as OpenSCAD writes a cylinder): no vertex inside the wall. The
  // clean mesh to match is a well-made cylinder remeshed to the same edge length (the
  // perfectly regular one is exact by symmetry, no fair yardstick).
  const TriangleMesh slivers = test::sliver_cylinder(10, 30, 96);
  const auto remeshed = field_of(slivers, field::FieldMethod::Heat, field::RemeshMode::Auto, 0.8);
  EXPECT_GT(remeshed.remesh.faces_remeshed, 0u);
  const auto clean = field_of(test::cylinder(10, 30, 80, 38), field::FieldMethod::Heat, field::RemeshMode::Always, 0.8);
  const auto wall = [](const Eigen::RowVector3d& p) { return radius(p) > 9.9 && p(2) > 1e-9 && p(2) < 29.9; };
  const auto height = [](const Eigen::RowVector3d& p) { return p(2); };
  const FieldError er = compare(remeshed, height, wall), ec = compare(clean, height, wall);
  ASSERT_GT(er.count, 500);
  EXPECT_LT(er.max_abs, 1.25 * ec.max_abs);
  EXPECT_LT(er.mean_abs, 1.25 * ec.mean_abs);
  EXPECT_LT(er.mean_abs, 0.005 * 30) << "half a per cent of the height";
  // Without remeshing the wall has no interior vertex at all: δ* cannot follow the height.
  const auto raw = field_of(slivers, field::FieldMethod::Heat, field::RemeshMode::Never);
  EXPECT_EQ(compare(raw, height, wall).count, 0);
}

TEST(HeatGeodesics, SourcesAreZeroAndDistanceGrowsAwayFromThem) {
  const TriangleMesh m = test::cylinder(5, 10, 32, 10);
  std::vector<int> sources;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) == 0) sources.push_back(static_cast<int>(i));
  const Eigen::VectorXd d = heat_geodesics(m, sources);
  for (int s : sources) EXPECT_EQ(d(s), 0.0);
  // The top centre is the farthest point: height plus radius.
  EXPECT_NEAR(d.maxCoeff(), 15.0, 0.3);
}
