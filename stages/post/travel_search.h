#pragma once
// A travel route through free space for the transits that neither a straight lift along the
// nozzle axis nor the over-the-top route keeps clear of the printed part (travel.h; the
// paper's Step 3 only asks that travels do not collide, Section 3): A* on a cubic lattice in
// a box around the part, nodes free where the exact distance to printed material is at least
// the clearance, then the found polyline shortened by string pulling.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <vector>

namespace isolayer::post {

// What a travel may pass through: points at least `clearance` from printed material.
struct FreeSpace {
  // Unsigned distance to the printed material (infinity where nothing is printed).
  std::function<double(const Eigen::Vector3d&)> distance;
  double clearance = 1.0;   // mm
  double sample_mm = 0.5;  // spacing of the checked points along a segment, mm

  bool free(const Eigen::Vector3d& p) const { return distance(p) >= clearance; }
  // Every sampled point of the segment, both ends included, is free.
  bool clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
};

struct RouteSearchOptions {
  double spacing_mm = 1.0;           // of the lattice
  std::size_t max_expanded = 200000;  // A* gives up after expanding this many nodes
};

struct RouteSearch {
  // From `from` to `to`, string-pulled; every segment clear. Empty when no route was found.
  std::vector<Eigen::Vector3d> points;
  std::size_t expanded = 0;  // lattice nodes expanded
  bool gave_up = false;      // the budget ran out (false and no route: the reachable free lattice is exhausted)
};

// A free point where a route may begin or end, and the cost (length) of the move between it
// and the stroke end it stands for. A stroke end has several: the short escapes in different
// directions (travel.h), which may lie in different pockets of free space.
struct RouteEnd {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double cost = 0;
};

// A shortest route from one of `from` to one of `to` (all free) inside `box`, counting the
// ends' costs, then shortened; it runs from the chosen start's point to the chosen goal's.
// The lattice is anchored at from[0] with 26-neighbour moves, each checked with
// FreeSpace::clear; a start joins the lattice nodes, and a goal the nodes or starts, within two
// spacings whose segment to it is clear. Deterministic: fixed neighbour order, ties between
// equal costs broken by node index. No route when either list is empty.
RouteSearch search_route(const std::vector<RouteEnd>& from, const std::vector<RouteEnd>& to,
                         const Eigen::AlignedBox3d& box, const FreeSpace& space, const RouteSearchOptions& options);

// String pulling: one pass along the route dropping each waypoint whose neighbours (the last
// kept one and the next) are joined by a clear segment; repeated while it drops any.
std::vector<Eigen::Vector3d> shorten_route(std::vector<Eigen::Vector3d> route, const FreeSpace& space);

}  // namespace isolayer::post
