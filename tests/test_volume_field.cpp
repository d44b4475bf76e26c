// The volume field (issue 16): the geodesic distance from the base inside the solid, checked
// against exact answers, and its layers.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "clip_to_solid.h"
#include "csg.h"
#include "decomposition.h"
#include "error.h"
#include "field.h"
#include "mesh_io.h"
#include "mesh_geometry.h"
#include "shapes.h"
#include "volume_field.h"
#include "volume_decomposition.h"
#include "volume_layers.h"

using namespace isolayer;

namespace {

// The largest |u - exact| over the interior nodes at least `margin` inside the surface.
double max_error(const slice::VolumeField& g, const std::function<double(const Eigen::Vector3d&)>& exact, double margin) {
  double worst = 0;
  for (std::int64_t k = 0; k < g.nz; ++k)
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const auto v = std::size_t(g.index(i, j, k));
        if (!(g.sdf[v] < -margin)) continue;
        EXPECT_TRUE(std::isfinite(g.u[v]));
        worst = std::max(worst, std::abs(double(g.u[v]) - exact(g.position(i, j, k))));
      }
  return worst;
}

// The plain geodesic distance (no rise, volume_field.h), voxel h, band in voxels.
slice::VolumeFieldOptions distance_only(double h, int band) {
  slice::VolumeFieldOptions o{h, band};
  o.rise = 0;
  return o;
}

// A solid sphere of radius R about (0, 0, c), cut flat at z = 0 (c < R).
TriangleMesh cut_sphere(double R, double c, int segments) {
  const double a = std::sqrt(R * R - c * c), t0 = std::atan2(-c, a);
  std::vector<std::pair<double, double>> profile{{0, 0}, {a, 0}};
  for (int i = 1; i <= segments; ++i) {
    const double t = t0 + (std::numbers::pi / 2 - t0) * i / segments;
    profile.emplace_back(i == segments ? 0.0 : R * std::cos(t), c + R * std::sin(t));
  }
  return test::revolve(profile, 4 * segments);
}

}  // namespace

TEST(VolumeField, InACylinderItIsTheHeight) {
  const TriangleMesh part = test::cylinder(8, 20, 96, 20);
  const auto g = slice::solve_volume_field(part, 0.0, distance_only(0.4, 3));
  EXPECT_GT(g.inside_nodes, 10000u);
  EXPECT_EQ(g.unreached_nodes, 0u);
  // A plane front along the grid: the first-order update is exact.
  EXPECT_LT(max_error(g, [](const Eigen::Vector3d& p) { return p.z(); }, 0.0), 1e-4);
  // A level is the flat disc z = δ out to the wall.
  const slice::LevelCubes cubes(g);
  const auto pieces = slice::connected_patches(slice::clipped_level_set(cubes, 7.3));
  ASSERT_EQ(pieces.size(), 1u);
  // (by the wall the cubes reach into the extrapolated outside values: a few µm)
  EXPECT_LT((pieces[0].V.col(2).array() - 7.3).abs().maxCoeff(), 0.01);
  const double rim = pieces[0].V.leftCols(2).rowwise().norm().maxCoeff();
  EXPECT_NEAR(rim, 8.0, 0.05);
  EXPECT_NEAR(face_areas(pieces[0]).sum(), std::numbers::pi * 64, 0.02 * std::numbers::pi * 64);
  // Faces face up the field.
  const Points3 n = face_normals(pieces[0]);
  EXPECT_GT(n.col(2).minCoeff(), 0.99);
}

TEST(VolumeField, InASphereCutFlatItIsTheDistanceToTheBaseDisc) {
  // A convex solid: the geodesic distance inside is the straight distance to the base disc,
  // sqrt(z² + max(0, ρ - a)²): flat over the disc, round about its rim (a sphere about the
  // centre as the disc shrinks), as far as the inside reaches.
  const double R = 10, c = 4, a = std::sqrt(R * R - c * c), h = 0.3;
  const auto exact = [&](const Eigen::Vector3d& p) { return std::hypot(p.z(), std::max(0.0, std::hypot(p.x(), p.y()) - a)); };
  const double error = max_error(slice::solve_volume_field(cut_sphere(R, c, 48), 0.0, distance_only(h, 3)), exact, 0.0);
  // Measured: 0.25 mm (0.8 voxels) with the second-order update, 0.40 mm (1.3 voxels) with
  // the first-order one, round the base disc's rim.
  EXPECT_LT(error, h);
}

TEST(VolumeField, InAnLShapedPrismItTurnsTheCornerWithinAVoxel) {
  // An L in the x-z plane, extruded along y: a leg x in [0, 10] up from the base, an arm
  // x in [0, 30], z in [20, 30] overhanging to the right. Past the reflex edge (10, z = 20)
  // the shortest path runs up the leg's wall to the edge, then straight: 20 + |p - edge|.
  const TriangleMesh part = test::mesh_union(test::box(0, 0, 0, 10, 10, 30), test::box(5, 0, 20, 30, 10, 30));
  const double h = 0.25;
  const auto g = slice::solve_volume_field(part, 0.0, distance_only(h, 3));
  auto exact = [](const Eigen::Vector3d& p) {
    return p.x() <= 10 ? p.z() : 20 + std::hypot(p.x() - 10, p.z() - 20);
  };
  // Measured: 0.03 mm at h = 0.25 (the first-order update: 0.36 mm round the edge).
  EXPECT_LT(max_error(g, exact, 0.0), h);
  // The layers turn the corner: level 25 runs up the leg (z = 25) and then round the edge at
  // radius 5 into the arm, where it is vertical-ish, not flat.
  const slice::LevelCubes cubes(g);
  const auto pieces = slice::connected_patches(slice::clipped_level_set(cubes, 25));
  ASSERT_EQ(pieces.size(), 1u);
  const TriangleMesh& layer = pieces[0];
  int in_arm = 0;
  for (Eigen::Index v = 0; v < layer.V.rows(); ++v) {
    const Eigen::Vector3d p = layer.V.row(v).transpose();
    EXPECT_NEAR(exact(p), 25, h) << p.transpose();
    if (p.x() > 12) {
      ++in_arm;
      EXPECT_NEAR(std::hypot(p.x() - 10, p.z() - 20), 5, h);
    }
  }
  EXPECT_GT(in_arm, 100);
  EXPECT_GT(layer.V.col(0).maxCoeff(), 14.5);  // reaches x = 15 at the arm's floor
}

TEST(VolumeField, InAZigZagPrismItMatchesTheExactGeodesicWithinAVoxel) {
  // A polygon in the x-z plane extruded along y: a leg x in [0, 10] up from the base to
  // z = 20, an arm z in [20, 30] across to x = 30, a second leg x in [20, 30] up to z = 50.
  // The exact geodesic distance from the base is the shortest path in the polygon: straight up
  // over the first leg; past the reflex edge (10, 20) that edge's distance 20 plus the straight
  // line from it, as long as that line passes the second reflex edge (20, 30) below it;
  // beyond, round that edge too (20 + √200 + the line from it).
  const TriangleMesh part = test::mesh_union(test::mesh_union(test::box(0, 0, 0, 10, 10, 25), test::box(0, 0, 20, 30, 10, 30)),
                                             test::box(20, 0, 25, 30, 10, 50));
  auto exact = [](const Eigen::Vector3d& p) {
    const double x = p.x(), z = p.z();
    if (x <= 10 + 1e-6) return z;  // (nodes on the wall x = 10 lie there within float rounding)
    const double first = 20 + std::hypot(x - 10, z - 20);
    if (z <= 30 || 20 + (z - 20) * 10 / (x - 10) <= 30) return first;  // the line passes x = 20 at or below z = 30
    return 20 + std::sqrt(200.0) + std::hypot(x - 20, z - 30);
  };
  for (const double h : {0.25, 0.4}) {
    const auto g = slice::solve_volume_field(part, 0.0, distance_only(h, 3));
    EXPECT_EQ(g.unreached_nodes, 0u);
    // Measured: 0.048 mm at h = 0.25, 0.078 mm at h = 0.4 (the first-order update: 0.60 and
    // 0.86 mm, over two voxels, round the second edge).
    EXPECT_LT(max_error(g, exact, 0.0), h) << "voxel " << h;
  }
}

// A portal: two pillars x in [0, 6] and [34, 40] up from the base, a beam z in [24, 30]
// across. The fronts climb both pillars, turn the reflex edges (6, 24) and (34, 24) and meet
// head-on in the beam's middle, x = 20, where the level sets of the plain distance face each
// other (their normals nearly horizontal, opposed): no head fits between them. With the rise
// λ the field is that distance plus λ z exactly, and the levels meet in a valley: each side's
// normal is the unit vector from its edge plus λ up, about atan(1 / λ) from vertical.
TEST(VolumeField, WithARiseFrontsMeetingHeadOnMeetInAValley) {
  const TriangleMesh part = test::mesh_union(test::mesh_union(test::box(0, 0, 0, 6, 8, 30), test::box(34, 0, 0, 40, 8, 30)),
                                             test::box(0, 0, 24, 40, 8, 30));
  const double h = 0.25, rise = 0.9;
  const auto from_edge = [](const Eigen::Vector3d& p) {  // the side's edge, in the x-z plane
    return Eigen::Vector2d(p.x() - (p.x() < 20 ? 6.0 : 34.0), p.z() - 24);
  };
  const auto distance = [&](const Eigen::Vector3d& p) {
    if ((p.x() <= 6 + 1e-6 || p.x() >= 34 - 1e-6) || p.z() <= 24) return p.z();
    return 24 + from_edge(p).norm();
  };
  slice::VolumeFieldOptions o{h, 3};
  o.rise = rise;
  const auto g = slice::solve_volume_field(part, 0.0, o);
  EXPECT_EQ(g.unreached_nodes, 0u);
  EXPECT_LT(max_error(g, [&](const Eigen::Vector3d& p) { return distance(p) + rise * p.z(); }, 0.0), h);
  // The level through the beam's middle at mid-height.
  const double t = distance({20, 4, 27}) + rise * 27;
  const slice::LevelCubes cubes(g);
  const TriangleMesh level = slice::clipped_level_set(cubes, t);
  const Points3 n = face_normals(level);
  int near_crease[2] = {0, 0};
  for (Eigen::Index f = 0; f < level.F.rows(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += level.V.row(level.F(f, k)).transpose() / 3;
    const double off = c.x() - 20;
    if (std::abs(off) < 1 || std::abs(off) > 4 || c.z() < 25 || c.z() > 29) continue;
    const Eigen::Vector2d e = from_edge(c).normalized();
    const Eigen::Vector3d exact = Eigen::Vector3d(e.x(), 0, e.y() + rise).normalized();
    EXPECT_LT(std::acos(std::min(1.0, n.row(f).dot(exact))), 5 * std::numbers::pi / 180) << c.transpose();
    // Within 50° of vertical (the plain distance's normals lie about 78° from it), and
    // leaning towards the crease from both sides: a valley.
    EXPECT_GT(n(f, 2), std::cos(50 * std::numbers::pi / 180)) << c.transpose();
    EXPECT_GT(-off * n(f, 0), 0) << c.transpose();
    ++near_crease[off > 0];
  }
  EXPECT_GT(near_crease[0], 20);
  EXPECT_GT(near_crease[1], 20);
}

TEST(VolumeField, DecompositionOfACylinderIsEvenLayersAtTheInterval) {
  const test::VolumeLayers v = test::volume_layers(test::cylinder(8, 10, 64, 20));
  const slice::Decomposition& d = v.layers;
  EXPECT_EQ(d.method, slice::LayerMethod::Volume);
  ASSERT_EQ(d.levels.size(), 20u);  // 10 mm in τ0 = 0.5 steps
  EXPECT_EQ(d.intersections, 0u);
  for (const auto& l : d.levels) EXPECT_EQ(l.rectifications, 0);
  // The last level lies a hair (0.015 mm) below the top, and the 20 levels evenly up to it:
  // the field rises 1 + λ per mm here (the rise, volume_field.h), and its step is τ0 (1 + λ),
  // so that the layers are τ0 thick whatever the rise.
  const double rise = v.options.volume.rise;
  EXPECT_NEAR(d.levels.back().delta / 20, 0.5 * (1 + rise), 1e-3);
  const double interval = d.levels.back().delta / 20 / (1 + rise);
  EXPECT_NEAR(interval, 0.5, 1e-3);
  for (const auto& p : d.patches) {
    // Flat, oriented up, evenly thick, out to the wall. The
    // lowest levels bent by up to 0.13 mm at the wall while the field outside the part was
    // extrapolated node from node (its errors compounding); continued along the inside
    // gradient it is exact for u = z. The last level, 0.015 mm below the top, ends 0.1 mm
    // short of the rim: the trilinear signed distance rounds the sharp rim edge.
    const bool last = p.delta > 9.9;
    EXPECT_LT(p.mesh.V.col(2).maxCoeff() - p.mesh.V.col(2).minCoeff(), 1e-3) << "level " << p.delta;
    EXPECT_GT(face_normals(p.mesh).col(2).minCoeff(), 0.9999);
    EXPECT_NEAR(p.thickness.minCoeff(), interval, 1e-3);
    EXPECT_NEAR(p.thickness.maxCoeff(), interval, 1e-3);
    EXPECT_NEAR(p.mesh.V.leftCols(2).rowwise().norm().maxCoeff(), 8.0, last ? 0.12 : 0.01);
  }
}

// Deterministic whatever the thread count: the field and a level's layer, bit for bit.
TEST(VolumeField, OneAndTwoThreadsGiveTheSameFieldAndLayers) {
  const TriangleMesh part = test::mesh_union(test::box(0, 0, 0, 10, 10, 30), test::box(5, 0, 20, 30, 10, 30));
  const auto solve = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const auto g = slice::solve_volume_field(part, 0.0, slice::VolumeFieldOptions{0.25, 3});
    const slice::LevelCubes cubes(g);
    return std::make_pair(g.u, slice::clipped_level_set(cubes, 25));
  };
  const auto [u1, layer1] = solve(1);
  const auto [u2, layer2] = solve(2);
  ASSERT_EQ(u1.size(), u2.size());
  EXPECT_TRUE(u1 == u2);
  ASSERT_EQ(layer1.V.rows(), layer2.V.rows());
  EXPECT_TRUE(layer1.V == layer2.V);
  EXPECT_TRUE(layer1.F == layer2.F);
}

// Nodes on the part's faces belong to the solid, and no node outside does, whatever the
// rounding: a box whose faces run through grid nodes has exactly the nodes in [0, 10]² per
// row inside (OpenVDB's own sign flood was replaced by ray winding with exact predicates).
TEST(VolumeField, NodesOnTheFacesOfABoxAreInsideAndNoOthers) {
  const auto g = slice::solve_volume_field(test::box(0, 0, 0, 10, 10, 10), 0.0, distance_only(0.5, 3));
  // x, y: 21 nodes from 0 to 10; z: 0.25, 0.75, ... 9.75.
  EXPECT_EQ(g.inside_nodes, 21u * 21u * 20u);
  EXPECT_EQ(g.seed_nodes, 21u * 21u);
}

// A slot two voxels wide is outside the part (OpenVDB's sign flood filled it), so the level
// sets stop at its walls instead of bridging it.
TEST(VolumeField, ASlotTwoVoxelsWideIsOutsideAndSplitsTheLayers) {
  const double h = 0.3;
  const TriangleMesh part = test::mesh_difference(test::box(-10, -5, 0, 10, 5, 10), test::box(2, -6, 3, 2.6, 6, 11));
  const harmonic::SolidClipper solid(part);
  const auto g = slice::solve_volume_field(part, 0.0, distance_only(h, 7));
  EXPECT_GT(g.sample_sdf({2.3, 0, 6}), 0.2);
  EXPECT_GT(g.sample_sdf({2.15, 0, 6}), 0.1);
  const slice::LevelCubes cubes(g, 3), voxels(g, 1);
  const auto pieces = slice::level_pieces(cubes, voxels, 6.0, 0.1, h);
  ASSERT_EQ(pieces.size(), 2u);  // either side of the slot
  for (const auto& piece : pieces)
    for (Eigen::Index v = 0; v < piece.V.rows(); ++v) EXPECT_LT(solid.distance_outside(piece.V.row(v)), 0.05) << piece.V.row(v);
}

// Remeshing keeps a strip's corners: collapsed freely, a 0.8 mm strip's ends moved in by up
// to 0.6 mm at the 1 mm layer edge.
TEST(VolumeLayers, RemeshingKeepsTheCornersOfANarrowStrip) {
  TriangleMesh strip;  // 0.8 x 24 mm, 0.1 mm squares cut in two
  const int nx = 240, ny = 8;
  strip.V.resize((nx + 1) * (ny + 1), 3);
  strip.F.resize(2 * nx * ny, 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) strip.V.row(j * (nx + 1) + i) << -12 + 0.1 * i, -0.4 + 0.1 * j, 5;
  for (int j = 0, f = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      strip.F.row(f++) << a, a + 1, a + nx + 2;
      strip.F.row(f++) << a, a + nx + 2, a + nx + 1;
    }
  const TriangleMesh r = slice::remeshed_patch(strip, 1.0, 0.1);
  EXPECT_LT(r.V.rows(), strip.V.rows() / 10);
  EXPECT_NEAR(r.V.col(0).minCoeff(), -12, 1e-9);
  EXPECT_NEAR(r.V.col(0).maxCoeff(), 12, 1e-9);
  EXPECT_NEAR(r.V.col(1).minCoeff(), -0.4, 1e-9);
  EXPECT_NEAR(r.V.col(1).maxCoeff(), 0.4, 1e-9);
  EXPECT_NEAR(face_areas(r).sum(), 0.8 * 24, 1e-6);
}

// A pin 0.16 mm square and 3 mm tall on a block, between the 0.3 mm voxel's nodes: the field
// does not reach it, no bead (1 mm) could lay it, and the decomposition plans the block and
// names the pin (too_thin) instead of refusing the part; with beads narrower than a voxel's
// diagonal (0.4 mm) it refuses, naming the pin's vertex.
TEST(VolumeLayers, AFeatureThinnerThanAVoxelAndABeadIsNamedNotPrinted) {
  const TriangleMesh part = test::mesh_union(test::box(0, 0, 0, 10, 10, 5), test::box(4.92, 4.92, 4, 5.08, 5.08, 8));
  field::FieldOptions fo;
  fo.remesh = field::RemeshMode::Never;
  const auto f = field::compute_field(part, fo, "test");
  const harmonic::SolidClipper solid(f.mesh);
  slice::DecompositionOptions o;
  o.method = slice::LayerMethod::Volume;
  o.volume.voxel = 0.3;
  const auto d = slice::decompose(f, solid, o);
  EXPECT_GT(d.too_thin.vertices, 0u);
  EXPECT_NEAR(d.too_thin.max_distance, 3, 0.3);  // the pin's top, 3 mm above the block's top level
  EXPECT_NEAR(d.too_thin.worst.z(), 8, 1e-9);
  EXPECT_NEAR(d.volume.top, 5 * (1 + o.volume.rise), 0.3 * (1 + o.volume.rise));  // the block's top
  o.bead_width = 0.4;
  try {
    slice::decompose(f, solid, o);
    FAIL() << "a feature a 0.4 mm bead could lay was not printed and not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thinner than its 0.300000 mm voxel"), std::string::npos) << e.what();
  }
}

// The volume layers of thin features stay inside the part and reach its ends: walls 0.8, 1.2
// and 2 mm thick, a fin leaning 30°, a 1 mm cap on a post (tests/data/remesh/thin_features.scad).
TEST(VolumeLayers, ThinWallsFinsAndACapStayInsideThePart) {
  field::FieldOptions fo;
  const auto f = field::compute_field(read_solid(std::filesystem::path(ISOLAYER_SOURCE_DIR) / "tests/data/remesh/thin_features.off").mesh, fo, "test");
  const harmonic::SolidClipper solid(f.mesh);
  slice::DecompositionOptions o;
  o.method = slice::LayerMethod::Volume;
  o.volume.voxel = 0.3;
  o.fill.target_edge = 1.0;
  const auto d = slice::decompose(f, solid, o);
  // Measured: 0.000 mm (before: the 0.8 mm wall's layers up to 0.4 mm outside on fin.off).
  EXPECT_LE(d.outside.max, o.outside_tolerance) << d.outside.worst.transpose();
  EXPECT_EQ(d.outside.beyond_tolerance, 0u);
  EXPECT_LT(d.volume.top, (15 + o.volume.voxel) * (1 + o.volume.rise));  // the field rises 1 + λ per mm straight up
  // Every level of the walls (z 4 to 14) reaches the walls' ends, x = ±15, on each wall.
  for (const double wall_y : {-12.0, -8.0, -4.0}) {
    int levels = 0;
    for (const auto& p : d.patches) {
      const Eigen::RowVector3d lo = p.mesh.V.colwise().minCoeff(), hi = p.mesh.V.colwise().maxCoeff();
      if (lo.z() < 4 || hi.z() > 14 || lo.y() > wall_y || hi.y() < wall_y) continue;
      ++levels;
      EXPECT_NEAR(lo.x(), -15, 0.1) << "wall y = " << wall_y << ", level " << p.delta;
      EXPECT_NEAR(hi.x(), 15, 0.1) << "wall y = " << wall_y << ", level " << p.delta;
    }
    EXPECT_GE(levels, 18) << "wall y = " << wall_y;
  }
}
