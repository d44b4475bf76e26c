// Travels routed through free space where no lift is clear (stages/post/travel_search.h): the
// lattice search around a wall under a roof keeping the clearance, the same routes every time,
// enclosed strokes and too small a budget reported unresolved, the escape that leads on and
// the cheapest of several ends.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "post_fixtures.h"
#include "shapes.h"
#include "travel.h"
#include "travel_search.h"

using namespace isolayer;
using namespace isolayer::post;
using namespace isolayer::test;
using Vec3 = Eigen::Vector3d;

namespace {

// Exact distance from p to the triangle abc (closest point by Voronoi region, Ericson 5.1.5).
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Brute force over every triangle of `meshes` and the bed plane z = 0.
double distance_to(const std::vector<TriangleMesh>& meshes, const Vec3& q) {
  double best = q.z();
  for (const auto& m : meshes)
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      best = std::min(best, triangle_distance(q, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))));
  return best;
}

TriangleMesh wall_x0(double y0, double y1, double z1) {
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << 0, y0, 0, 0, y1, 0, 0, y1, z1, 0, y0, z1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}

// The runs of consecutive travel moves, each from its first waypoint to the next stroke's start.
std::vector<std::vector<Move>> travel_runs(const std::vector<Move>& moves) {
  std::vector<std::vector<Move>> runs;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (moves[i].kind != Move::Kind::Travel) continue;
    if (i == 0 || moves[i - 1].kind != Move::Kind::Travel) runs.emplace_back();
    runs.back().push_back(moves[i]);
  }
  return runs;
}

// Pockets under a printed roof (z = 10) either side of a printed wall (x = 0) that reaches up
// to it: from the roof's top into the pocket x < 0, and from there into x > 0, no lift along
// the vertical axes and no route over the top is clear; the way is around the wall's end.
struct Pockets {
  std::vector<TriangleMesh> patches = {test::combined(rectangle(-10, 10, -10, 10, 10), wall_x0(-10, 10, 10)),
                                       rectangle(-8, 8, -4, 4, 0.5)};
  path::Toolpath toolpath;
  Pockets() {
    const std::vector<Vec3> up = {Vec3::UnitZ(), Vec3::UnitZ()};
    path::Pass roof;
    roof.strokes = {stroke({Vec3(-4, 0, 10), Vec3(4, 0, 10)}, up)};
    path::Pass floor;
    floor.order = 1;
    floor.patch = 1;
    floor.strokes = {stroke({Vec3(-5, -2, 0.5), Vec3(-5, 2, 0.5)}, up), stroke({Vec3(5, 2, 0.5), Vec3(5, -2, 0.5)}, up)};
    toolpath.passes = {roof, floor};
  }
};

}  // namespace

TEST(TravelSearch, RoutesAroundAWallUnderARoofKeepingTheClearance) {
  const Pockets pockets;
  const TravelOptions o;
  const MovePlan plan = plan_moves(pockets.toolpath, pockets.patches, o);
  EXPECT_EQ(plan.stats.searched, 2u);
  EXPECT_EQ(plan.stats.unresolved, 0u);
  EXPECT_TRUE(plan.stats.unresolved_travels.empty());
  const auto runs = travel_runs(plan.moves);
  ASSERT_EQ(runs.size(), 4u);  // into the first stroke, the two searched travels, the last lift
  for (std::size_t r = 1; r <= 2; ++r) {
    const auto& run = runs[r];
    ASSERT_GE(run.size(), 4u) << "a searched route has waypoints beside the lifts";
    // The axis turns only between the ends: the strokes' axes at the first and last waypoint.
    EXPECT_TRUE(run.front().axis.isApprox(Vec3::UnitZ()));
    EXPECT_TRUE(run[run.size() - 2].axis.isApprox(Vec3::UnitZ()));
    // Every checked segment (between the first and the last waypoint) keeps the clearance at
    // its sampled points, and, between samples, within half a sample spacing of it.
    bool around = false;
    for (std::size_t i = 1; i + 1 < run.size(); ++i) {
      const Vec3 a = run[i - 1].tip, b = run[i].tip;
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / o.sample_mm)));
      for (int k = 0; k <= n; ++k) {
        const Vec3 q = a + (b - a) * (static_cast<double>(k) / n);
        EXPECT_GE(distance_to(pockets.patches, q), o.clearance_mm - 1e-9) << "at " << q.transpose();
      }
      for (int k = 0; k <= 400; ++k) {
        const Vec3 q = a + (b - a) * (k / 400.0);
        EXPECT_GE(distance_to(pockets.patches, q), o.clearance_mm - o.sample_mm / 2) << "at " << q.transpose();
      }
      around = around || std::abs(b.y()) > 10 + o.clearance_mm - 1e-9 || std::abs(b.x()) > 10 + o.clearance_mm - 1e-9;
    }
    EXPECT_TRUE(around) << "travel " << r << " passes the roof's edge";
  }
}

TEST(TravelSearch, SameRoutesEveryTime) {
  const Pockets pockets;
  const MovePlan a = plan_moves(pockets.toolpath, pockets.patches, TravelOptions{});
  const MovePlan b = plan_moves(pockets.toolpath, pockets.patches, TravelOptions{});
  ASSERT_EQ(a.moves.size(), b.moves.size());
  for (std::size_t i = 0; i < a.moves.size(); ++i) {
    EXPECT_EQ(a.moves[i].tip, b.moves[i].tip) << i;
    EXPECT_EQ(a.moves[i].axis, b.moves[i].axis) << i;
  }
  EXPECT_EQ(a.stats.search_expanded, b.stats.search_expanded);
}

TEST(TravelSearch, AnEnclosedStrokeIsReportedUnresolvedNotRouted) {
  // A closed printed box over the second stroke of the floor: no route reaches it.
  const std::vector<TriangleMesh> patches = {test::box(2, -4, 0, 8, 4, 6), rectangle(-8, 8, -4, 4, 0.5)};
  const std::vector<Vec3> up = {Vec3::UnitZ(), Vec3::UnitZ()};
  path::Pass lid;
  lid.strokes = {stroke({Vec3(3, 0, 6), Vec3(7, 0, 6)}, up)};
  path::Pass floor;
  floor.order = 1;
  floor.patch = 1;
  floor.strokes = {stroke({Vec3(-5, -2, 0.5), Vec3(-5, 2, 0.5)}, up), stroke({Vec3(5, 2, 0.5), Vec3(5, -2, 0.5)}, up)};
  path::Toolpath tp;
  tp.passes = {lid, floor};
  const MovePlan plan = plan_moves(tp, patches, TravelOptions{});
  EXPECT_EQ(plan.stats.unresolved, 1u);
  ASSERT_EQ(plan.stats.unresolved_travels.size(), 1u);
  const UnresolvedTravel& u = plan.stats.unresolved_travels[0];
  EXPECT_EQ(u.travel, 2u);  // 0: to the lid, 1: to the first floor stroke, 2: into the box
  EXPECT_EQ(u.layer.patch, 1);
  EXPECT_TRUE(u.from.isApprox(Vec3(-5, 2, 0.5)));
  EXPECT_TRUE(u.to.isApprox(Vec3(5, 2, 0.5)));
  EXPECT_GT(plan.stats.search_expanded, 0u);
}

namespace {

// `m` without the faces lying in the plane z = `z` (a box with its bottom open).
TriangleMesh without_faces_at(const TriangleMesh& m, double z) {
  std::vector<Eigen::Vector3i> kept;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (!(m.V(m.F(f, 0), 2) == z && m.V(m.F(f, 1), 2) == z && m.V(m.F(f, 2), 2) == z)) kept.push_back(m.F.row(f));
  TriangleMesh out;
  out.V = m.V;
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) out.F.row(static_cast<Eigen::Index>(f)) = kept[f].transpose();
  return out;
}

// A room printed first (walls and roof of [-2, 2] x [-6, 6] x [5.5, 9], open below), then a
// shelf at z = 5 under it and on beyond it to y = 14, 0.5 mm below the walls' lower edges:
// once the shelf is printed the room is closed to anything that keeps the clearance. The
// shelf's two strokes run along y with the nozzle leaning along the shelf (as where a layer
// folds, cf. cow.obj), the first in the room tilted up, the second beyond it tilted down: from
// the first stroke's end the first free escape (travel.h) leads up into the closed room, the
// only way on is the one down under the shelf.
struct Room {
  std::vector<TriangleMesh> patches = {without_faces_at(test::box(-2, -6, 5.5, 2, 6, 9), 5.5), rectangle(-2, 2, -6, 14, 5)};
  path::Toolpath toolpath;
  Room() {
    path::Pass roof;
    roof.strokes = {stroke({Vec3(0, -4, 9), Vec3(0, 4, 9)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
    path::Pass shelf;
    shelf.order = 1;
    shelf.patch = 1;
    const Vec3 up = Vec3(1, 0, 0.3).normalized(), down = Vec3(-1, 0, -0.3).normalized();
    shelf.strokes = {stroke({Vec3(-1, -3, 5), Vec3(-1, 3, 5)}, {up, up}), stroke({Vec3(1, 9, 5), Vec3(1, 12, 5)}, {down, down})};
    toolpath.passes = {roof, shelf};
  }
};

}  // namespace

TEST(TravelSearch, AStrokeEndWithFreeSpaceOnTwoSidesLeavesByTheSideThatLeadsOn) {
  const Room room;
  const TravelOptions o;
  const MovePlan plan = plan_moves(room.toolpath, room.patches, o);
  EXPECT_EQ(plan.stats.unresolved, 0u);  // before every escape was a candidate: travel 2, the room's
  EXPECT_EQ(plan.stats.searched, 2u);    // only free escape from the first stroke's end, unresolved
  const auto runs = travel_runs(plan.moves);
  ASSERT_EQ(runs.size(), 4u);  // into the roof stroke, into the room, to the second stroke, the last lift
  const auto& run = runs[2];
  ASSERT_GE(run.size(), 3u);
  // Out under the shelf, not up into the closed room: the checked part of the route (from the
  // first waypoint to the last) starts below the shelf, never enters the room and keeps the
  // clearance from everything printed, the shelf's own strokes included.
  const std::vector<TriangleMesh> printed = {room.patches[0], room.patches[1]};
  for (std::size_t i = 1; i + 1 < run.size(); ++i) {
    const Vec3 a = run[i - 1].tip, b = run[i].tip;
    for (int k = 0; k <= 200; ++k) {
      const Vec3 q = a + (b - a) * (k / 200.0);
      EXPECT_FALSE(std::abs(q.x()) < 2 && std::abs(q.y()) < 6 && q.z() > 5 && q.z() < 9) << "at " << q.transpose();
      EXPECT_GE(distance_to(printed, q), o.clearance_mm - o.sample_mm / 2) << "at " << q.transpose();
    }
  }
  EXPECT_LT(run.front().tip.z(), 5 - o.clearance_mm);
  // Each end of the route a short move from its stroke end.
  EXPECT_LE((run.front().tip - Vec3(-1, 3, 5)).norm(), o.lift_mm + 1e-9);
  EXPECT_LE((run[run.size() - 2].tip - Vec3(1, 9, 5)).norm(), o.lift_mm + 1e-9);
  EXPECT_TRUE(run.back().tip.isApprox(Vec3(1, 9, 5)));
}

TEST(TravelSearch, OfSeveralEndsTheCheapestRouteIsTaken) {
  // No printed material: from two starts to two goals the search takes the pair with the
  // cheapest sum of end costs and lattice length (1 mm lattice, 26 neighbours): 0.5 + 10 + 1 =
  // 11.5 beats 3 + 10 + 0 = 13 and 0.5 + (4√2 + 6) + 0 = 12.2, though that last pair is 11.3
  // in a straight line: the pairs are compared on the lattice, before string pulling.
  const FreeSpace space{[](const Vec3&) { return std::numeric_limits<double>::infinity(); }, 1.0, 0.5};
  const std::vector<RouteEnd> from = {{Vec3(0, 0, 5), 3.0}, {Vec3(0, 4, 5), 0.5}};
  const std::vector<RouteEnd> to = {{Vec3(10, 0, 5), 0.0}, {Vec3(10, 4, 5), 1.0}};
  const Eigen::AlignedBox3d box(Vec3(-5, -5, 0), Vec3(15, 10, 10));
  const RouteSearch r = search_route(from, to, box, space, RouteSearchOptions{});
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(r.points.front().isApprox(Vec3(0, 4, 5)));
  EXPECT_TRUE(r.points.back().isApprox(Vec3(10, 4, 5)));
  EXPECT_TRUE(search_route({}, to, box, space, RouteSearchOptions{}).points.empty());
}

TEST(TravelSearch, ABudgetTooSmallCountsTheTravelUnresolved) {
  const Pockets pockets;
  TravelOptions o;
  o.search.max_expanded = 1;
  const MovePlan plan = plan_moves(pockets.toolpath, pockets.patches, o);
  EXPECT_EQ(plan.stats.searched, 0u);
  EXPECT_EQ(plan.stats.unresolved, 2u);
}
