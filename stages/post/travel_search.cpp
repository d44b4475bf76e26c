#include "travel_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

namespace isolayer::post {
namespace {

using Vec3 = Eigen::Vector3d;
using Cell = Eigen::Array3i;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The lattice points origin + spacing·(i, j, k) inside a box, numbered row by row.
class Lattice {
 public:
  Lattice(const Vec3& origin, double spacing, const Eigen::AlignedBox3d& box)
      : origin_(origin), spacing_(spacing),
        lo_(((box.min() - origin) / spacing).array().ceil().cast<int>()),
        size_(((box.max() - origin) / spacing).array().floor().cast<int>() - lo_ + 1) {}

  bool inside(const Cell& c) const { return ((c - lo_) >= 0).all() && ((c - lo_) < size_).all(); }
  std::int64_t index(const Cell& c) const {
    const Cell r = c - lo_;
    return (static_cast<std::int64_t>(r.z()) * size_.y() + r.y()) * size_.x() + r.x();
  }
  Cell cell(std::int64_t i) const {
    const std::int64_t x = i % size_.x(), yz = i / size_.x();
    return lo_ + Cell(static_cast<int>(x), static_cast<int>(yz % size_.y()), static_cast<int>(yz / size_.y()));
  }
  Vec3 point(const Cell& c) const { return origin_ + spacing_ * c.cast<double>().matrix(); }
  Cell nearest(const Vec3& p) const { return ((p - origin_) / spacing_).array().round().cast<int>(); }
  // One past the last node.
  std::int64_t end() const { return static_cast<std::int64_t>(size_.x()) * size_.y() * size_.z(); }

 private:
  Vec3 origin_;
  double spacing_;
  Cell lo_, size_;
};

// The 26 neighbour offsets, in a fixed order.
std::vector<Cell> neighbour_offsets() {
  std::vector<Cell> d;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x || y || z) d.emplace_back(x, y, z);
  return d;
}

// Node ids: the lattice's [0, end), then one per goal, then one per start.
class AStar {
 public:
  AStar(const std::vector<RouteEnd>& from, const std::vector<RouteEnd>& to, const Eigen::AlignedBox3d& box,
        const FreeSpace& space, const RouteSearchOptions& o)
      : from_(from), to_(to), space_(space), o_(o), lattice_(from.front().point, o.spacing_mm, box),
        goals_(lattice_.end()), starts_(goals_ + static_cast<std::int64_t>(to.size())) {}

  RouteSearch run() {
    RouteSearch r;
    for (std::size_t k = 0; k < from_.size(); ++k)
      relax(starts_ + static_cast<std::int64_t>(k), -1, from_[k].cost, from_[k].point);
    while (!open_.empty()) {
      const auto [f, id] = open_.top();
      open_.pop();
      Node& n = nodes_[id];
      if (n.closed) continue;
      n.closed = true;
      if (goal(id)) {
        r.points = shorten_route(path_to(id), space_);
        break;
      }
      if (r.expanded == o_.max_expanded) {
        r.gave_up = true;
        break;
      }
      ++r.expanded;
      expand(id, n.g);
    }
    return r;
  }

 private:
  struct Node {
    double g = kInf;
    std::int64_t parent = -1;
    bool closed = false;
  };
  struct Open {
    double f;
    std::int64_t id;
    bool operator>(const Open& b) const { return f != b.f ? f > b.f : id > b.id; }
  };

  bool goal(std::int64_t id) const { return id >= goals_ && id < starts_; }
  const RouteEnd& end_of(std::int64_t id) const {
    return goal(id) ? to_[static_cast<std::size_t>(id - goals_)] : from_[static_cast<std::size_t>(id - starts_)];
  }
  // The cheapest way on to any goal, were it straight: never more than the true rest.
  double heuristic(const Vec3& p) const {
    double h = kInf;
    for (const RouteEnd& t : to_) h = std::min(h, (t.point - p).norm() + t.cost);
    return h;
  }
  Vec3 point(std::int64_t id) const { return id < goals_ ? lattice_.point(lattice_.cell(id)) : end_of(id).point; }

  // Exact distance of a node to the printed material, asked once per search.
  double distance(std::int64_t id, const Vec3& p) {
    auto [it, fresh] = distance_.emplace(id, 0.0);
    if (fresh) it->second = space_.distance(p);
    return it->second;
  }

  // A segment between two free nodes: clear at once where neither end is closer to printed
  // material than the clearance plus half the segment (every point of it is within half its
  // length of an end), else sampled.
  bool edge_clear(const Vec3& a, double da, const Vec3& b, double db) const {
    return std::min(da, db) - (b - a).norm() / 2 >= space_.clearance || space_.clear(a, b);
  }

  bool improves(std::int64_t id, double g) const {
    const auto it = nodes_.find(id);
    return it == nodes_.end() || (!it->second.closed && it->second.g > g);
  }

  // A goal's cost is in its g, and nothing is left to estimate there.
  void relax(std::int64_t id, std::int64_t parent, double g, const Vec3& p) {
    Node& n = nodes_[id];
    n.g = g;
    n.parent = parent;
    open_.push({goal(id) ? g : g + heuristic(p), id});
  }

  // To the lattice node at `nc` from node `id` at p, if free and the segment clear.
  void step(std::int64_t id, const Vec3& p, double g, const Cell& nc) {
    if (!lattice_.inside(nc)) return;
    const std::int64_t nid = lattice_.index(nc);
    const Vec3 q = lattice_.point(nc);
    const double ng = g + (q - p).norm();
    if (!improves(nid, ng)) return;
    const double dq = distance(nid, q);
    if (dq < space_.clearance || !edge_clear(p, distance(id, p), q, dq)) return;
    relax(nid, id, ng, q);
  }

  void expand(std::int64_t id, double g) {
    const Vec3 p = point(id);
    if (id < goals_) {
      const Cell c = lattice_.cell(id);
      for (const Cell& d : offsets_) step(id, p, g, c + d);
    } else if (const Cell c = lattice_.nearest(p); lattice_.point(c) == p) {  // a start on the lattice
      step(id, p, g, c);
    } else {  // a start between nodes: on to those within two spacings
      for (int z = -2; z <= 2; ++z)
        for (int y = -2; y <= 2; ++y)
          for (int x = -2; x <= 2; ++x)
            if ((lattice_.point(c + Cell(x, y, z)) - p).norm() <= 2 * o_.spacing_mm) step(id, p, g, c + Cell(x, y, z));
    }
    for (std::size_t k = 0; k < to_.size(); ++k) {
      const std::int64_t gid = goals_ + static_cast<std::int64_t>(k);
      const double to_goal = (to_[k].point - p).norm();
      const double ng = g + to_goal + to_[k].cost;
      if (to_goal <= 2 * o_.spacing_mm && improves(gid, ng) && space_.clear(p, to_[k].point))
        relax(gid, id, ng, to_[k].point);
    }
  }

  // The points back to the start, without the repeat where a start is a lattice node.
  std::vector<Vec3> path_to(std::int64_t id) const {
    std::vector<Vec3> back;
    for (; id >= 0; id = nodes_.at(id).parent)
      if (back.empty() || point(id) != back.back()) back.push_back(point(id));
    return {back.rbegin(), back.rend()};
  }

  const std::vector<RouteEnd>& from_;
  const std::vector<RouteEnd>& to_;
  const FreeSpace& space_;
  const RouteSearchOptions& o_;
  Lattice lattice_;
  std::int64_t goals_, starts_;
  std::vector<Cell> offsets_ = neighbour_offsets();
  std::unordered_map<std::int64_t, Node> nodes_;
  std::unordered_map<std::int64_t, double> distance_;
  std::priority_queue<Open, std::vector<Open>, std::greater<>> open_;
};

}  // namespace

bool FreeSpace::clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / sample_mm)));
  for (int i = 0; i <= n; ++i)
    if (!free(a + (b - a) * (static_cast<double>(i) / n))) return false;
  return true;
}

RouteSearch search_route(const std::vector<RouteEnd>& from, const std::vector<RouteEnd>& to,
                         const Eigen::AlignedBox3d& box, const FreeSpace& space, const RouteSearchOptions& options) {
  if (from.empty() || to.empty()) return {};
  Eigen::AlignedBox3d b = box;
  for (const auto* ends : {&from, &to})
    for (const RouteEnd& e : *ends) b.extend(e.point);
  return AStar(from, to, b, space, options).run();
}

std::vector<Eigen::Vector3d> shorten_route(std::vector<Eigen::Vector3d> route, const FreeSpace& space) {
  for (bool dropped = true; dropped && route.size() > 2;) {
    dropped = false;
    std::vector<Eigen::Vector3d> kept = {route.front()};
    for (std::size_t k = 1; k + 1 < route.size(); ++k) {
      if (space.clear(kept.back(), route[k + 1])) {
        dropped = true;
        continue;
      }
      kept.push_back(route[k]);
    }
    kept.push_back(route.back());
    route = std::move(kept);
  }
  return route;
}

}  // namespace isolayer::post
