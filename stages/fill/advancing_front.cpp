// The paper's planar triangulation (Section 2.2, Fig. 9): the polygon's boundary is the
// initial front; at the front's smallest angle α_m one, two or three triangles are cut off
// and the front moves inward until it closes; Lawson flips then make the mesh Delaunay.
//
// Robustness comes from checking every step before taking it: the new triangles must be
// counter-clockwise and non-degenerate, their new edges must not touch the front, no front
// vertex may lie in them, and new points must lie inside the front. When a rule of Fig. 9
// fails the check, the next option is tried: another merge, the simpler rule, the next
// smallest angle. The plain triangle of Fig. 9(a) at an ear always passes (every simple
// polygon has an ear), so the front always advances; a budget on new points, after which
// only ears are cut, bounds the work.
#include "advancing_front.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace isolayer::fill {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Fig. 9's thresholds on the smallest front angle α_m.
constexpr double kOneTriangleMax = 80 * kDeg;   // (a): close α_m with one triangle
constexpr double kTwoTrianglesMax = 130 * kDeg;  // (b): two, new point on the bisector; (c) above
// Angles within this of 0 or of a wedge's opening count as on its side, not inside it.
constexpr double kAngleEps = 1e-9;
// A triangle is degenerate when twice its area is below this times its longest edge squared
// (its smallest angle is then below about 1e-10 rad).
constexpr double kFlatness = 1e-10;
// A new point closer than this times its distance to ρ_m to a front edge would make a sliver
// at the next step; it is merged with a front vertex instead.
constexpr double kClearance = 0.4;

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

// Angle swept counter-clockwise from direction u to direction v, in [0, 2π).
double ccw_angle(const Vec2& u, const Vec2& v) {
  const double a = std::atan2(cross(u, v), u.dot(v));
  return a < 0 ? a + 2 * kPi : a;
}

Vec2 rotate(const Vec2& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * u.x() - s * u.y(), s * u.x() + c * u.y()};
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Which side of the line a→b the point p is on: +1 left, -1 right, 0 within eps of the line.
int side(const Vec2& a, const Vec2& b, const Vec2& p, double eps) {
  const double len = (b - a).norm();
  const double d = len > 0 ? orient(a, b, p) / len : 0.0;
  return d > eps ? 1 : (d < -eps ? -1 : 0);
}

// p, known to be on the line a→b, lies between a and b (eps either way).
bool within_segment(const Vec2& p, const Vec2& a, const Vec2& b, double eps) {
  const Vec2 d = b - a;
  const double len = d.norm();
  return (p - a).dot(d) >= -eps * len && (p - b).dot(-d) >= -eps * len;
}

// Closed segments p1p2 and q1q2 cross or touch (within eps).
bool segments_touch(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2, double eps) {
  const int s1 = side(p1, p2, q1, eps), s2 = side(p1, p2, q2, eps);
  const int s3 = side(q1, q2, p1, eps), s4 = side(q1, q2, p2, eps);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  return (s1 == 0 && within_segment(q1, p1, p2, eps)) || (s2 == 0 && within_segment(q2, p1, p2, eps)) ||
         (s3 == 0 && within_segment(p1, q1, q2, eps)) || (s4 == 0 && within_segment(p2, q1, q2, eps));
}

// p is inside the counter-clockwise triangle abc or on its sides (within eps).
bool in_closed_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double eps) {
  return side(a, b, p, eps) >= 0 && side(b, c, p, eps) >= 0 && side(c, a, p, eps) >= 0;
}

// Direction apex→p lies strictly inside the wedge swept counter-clockwise from apex→from to
// apex→to.
bool in_wedge(const Vec2& apex, const Vec2& from, const Vec2& to, const Vec2& p) {
  const double opening = ccw_angle(from - apex, to - apex);
  const double theta = ccw_angle(from - apex, p - apex);
  return theta > kAngleEps && theta < opening - kAngleEps;
}

double signed_area(const Points2& loop) {
  double a = 0;
  for (Eigen::Index i = 0, n = loop.rows(); i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    a += loop(i, 0) * loop(j, 1) - loop(j, 0) * loop(i, 1);
  }
  return a / 2;
}

void check_input(const PolygonWithHoles& polygon, const AdvancingFrontOptions& options) {
  if (!(options.target_edge > 0) || !std::isfinite(options.target_edge))
    throw std::invalid_argument("advancing_front: target_edge must be positive, got " +
                                std::to_string(options.target_edge));
  if (polygon.loops.empty()) throw std::invalid_argument("advancing_front: the polygon has no loops");
  for (std::size_t l = 0; l < polygon.loops.size(); ++l) {
    const Points2& loop = polygon.loops[l];
    const std::string name = "advancing_front: loop " + std::to_string(l);
    if (loop.rows() < 3) throw std::invalid_argument(name + " has fewer than 3 points");
    if (!loop.allFinite()) throw std::invalid_argument(name + " has a non-finite coordinate");
    const double area = signed_area(loop);
    if (l == 0 && !(area > 0)) throw std::invalid_argument(name + " (outer) must be counter-clockwise");
    if (l > 0 && !(area < 0)) throw std::invalid_argument(name + " (a hole) must be clockwise");
  }
}

// The front: closed chains of nodes bounding the part not yet triangulated, which lies on
// their left. A mesh vertex may sit at several nodes (both sides of a hole's bridge, or a
// vertex where the front has split in two); each node has its own wedge.
struct Front {
  std::vector<int> vertex, prev, next;
  std::vector<char> alive;
  int alive_count = 0;

  int add(int v) {
    vertex.push_back(v);
    prev.push_back(-1);
    next.push_back(-1);
    alive.push_back(1);
    ++alive_count;
    return static_cast<int>(vertex.size()) - 1;
  }
  void link(int a, int b) {
    next[a] = b;
    prev[b] = a;
  }
  void kill(int n) {
    if (alive[n]) --alive_count;
    alive[n] = 0;
  }
  std::vector<int> alive_nodes() const {
    std::vector<int> out;
    for (int n = 0; n < static_cast<int>(vertex.size()); ++n)
      if (alive[n]) out.push_back(n);
    return out;
  }
};

// One way to advance the front at node m: the chain that replaces m between a = prev(m) and
// b = next(m), in front order. An entry is a new point or an existing front node it was
// merged with. The new triangles are the fan around m from b through the chain to a.
struct Slot {
  int node = -1;  // >= 0: an existing front node
  Vec2 point = Vec2::Zero();
};
using Chain = std::vector<Slot>;  // empty: Fig. 9(a)'s single triangle <a, m, b>

// The fan of a candidate: its rim from b to a, positions and vertex ids (new points get
// negative ids, distinct from the mesh's).
struct Fan {
  Vec2 centre;
  int centre_id;
  std::vector<Vec2> rim;
  std::vector<int> rim_id;
};

class FrontMesher {
 public:
  FrontMesher(const PolygonWithHoles& polygon, const AdvancingFrontOptions& options)
      : polygon_(polygon), target_(options.target_edge) {
    add_polygon_vertices();
    build_front();
    set_budgets();
  }

  PlanarMesh run() {
    for (long step = 0; front_.alive_count > 0; ++step) {
      if (step > max_steps_)
        throw std::runtime_error("advancing_front: no convergence after " + std::to_string(max_steps_) +
                                 " steps (" + std::to_string(front_.alive_count) + " front nodes left)");
      if (!advance_once())
        throw std::runtime_error("advancing_front: the front cannot advance (" +
                                 std::to_string(front_.alive_count) +
                                 " front nodes left); is the polygon simple, with its holes inside and apart?");
    }
    return result();
  }

 private:
  // --- Setup -------------------------------------------------------------------------------

  void add_polygon_vertices() {
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t l = 0; l < polygon_.loops.size(); ++l) {
      loop_offset_.push_back(static_cast<int>(points_.size()));
      const Points2& loop = polygon_.loops[l];
      for (Eigen::Index i = 0; i < loop.rows(); ++i) {
        const Vec2 p(loop(i, 0), loop(i, 1));
        points_.push_back(p);
        source_.push_back({static_cast<int>(l), static_cast<int>(i), 0.0});
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    eps_ = 1e-9 * (hi - lo).norm();  // length tolerance of the predicates, relative to the size
  }

  int loop_size(int l) const { return static_cast<int>(polygon_.loops[l].rows()); }
  int loop_vertex(int l, int i) const { return loop_offset_[l] + (i % loop_size(l) + loop_size(l)) % loop_size(l); }

  void build_front() {
    int first = -1, last = -1;
    for (int i = 0; i < loop_size(0); ++i) {
      const int n = front_.add(loop_vertex(0, i));
      if (first < 0) first = n;
      if (last >= 0) front_.link(last, n);
      last = n;
    }
    front_.link(last, first);
    bridge_holes();
  }

  // Hole elimination: each hole is cut open along a bridge from its rightmost vertex M to a
  // front vertex V it can see, giving one front ... V, M, hole ..., M, V ... whose two
  // copies of V and of M are the same mesh vertices. Holes go in decreasing order of their
  // rightmost x, so the ray from M towards +x meets only the front built so far and some
  // front vertex is visible from M (the usual argument of ear-clipping hole elimination).
  void bridge_holes() {
    std::vector<int> holes;
    for (int l = 1; l < static_cast<int>(polygon_.loops.size()); ++l) holes.push_back(l);
    auto max_x = [&](int l) { return polygon_.loops[l].col(0).maxCoeff(); };
    std::stable_sort(holes.begin(), holes.end(), [&](int a, int b) { return max_x(a) > max_x(b); });
    for (std::size_t k = 0; k < holes.size(); ++k)
      bridge_hole(holes[k], std::vector<int>(holes.begin() + static_cast<long>(k), holes.end()));
  }

  void bridge_hole(int hole, const std::vector<int>& unbridged) {
    int m = 0;
    for (int i = 1; i < loop_size(hole); ++i)
      if (points_[loop_vertex(hole, i)].x() > points_[loop_vertex(hole, m)].x()) m = i;
    const Vec2& pm = points_[loop_vertex(hole, m)];
    std::vector<int> nodes = front_.alive_nodes();
    std::sort(nodes.begin(), nodes.end(), [&](int a, int b) {
      return (pos(a) - pm).squaredNorm() < (pos(b) - pm).squaredNorm();
    });
    for (int v : nodes) {
      if (!can_bridge(v, hole, m, unbridged)) continue;
      splice_hole(v, hole, m);
      return;
    }
    throw std::runtime_error("advancing_front: hole " + std::to_string(hole) +
                             " sees no vertex of the outer front; is it inside the polygon and apart from the other loops?");
  }

  // The bridge v–M leaves v and M into the region (inside both wedges) and touches no front
  // or hole edge but those at its own ends.
  bool can_bridge(int v, int hole, int m, const std::vector<int>& unbridged) const {
    const int vm = loop_vertex(hole, m);
    const Vec2 &pv = pos(v), &pm = points_[vm];
    if (!in_node_wedge(v, pm)) return false;
    // Holes are clockwise, so the region's wedge at M turns from the next vertex to the previous.
    if (!in_wedge(pm, points_[loop_vertex(hole, m + 1)], points_[loop_vertex(hole, m - 1)], pv)) return false;
    for (int n : front_.alive_nodes()) {
      const int u = front_.vertex[n], w = front_.vertex[front_.next[n]];
      if (u != front_.vertex[v] && w != front_.vertex[v] && segments_touch(pv, pm, points_[u], points_[w], eps_))
        return false;
    }
    for (int h : unbridged)
      for (int i = 0; i < loop_size(h); ++i) {
        const int u = loop_vertex(h, i), w = loop_vertex(h, i + 1);
        if (u != vm && w != vm && segments_touch(pv, pm, points_[u], points_[w], eps_)) return false;
      }
    return true;
  }

  void splice_hole(int v, int hole, int m) {
    const int after = front_.next[v];
    int cur = v;
    for (int i = 0; i <= loop_size(hole); ++i) {  // M, the hole in its order, M again
      const int n = front_.add(loop_vertex(hole, m + i));
      front_.link(cur, n);
      cur = n;
    }
    const int v_again = front_.add(front_.vertex[v]);
    front_.link(cur, v_again);
    front_.link(v_again, after);
  }

  // The number of new points an advancing front at this edge length needs is about the area
  // over that of an equilateral triangle's worth (√3/2 t²); four times that, plus the
  // boundary, is a generous budget. Beyond it only ears are cut, each removing a node.
  void set_budgets() {
    double area = 0;
    for (const Points2& loop : polygon_.loops) area += signed_area(loop);
    const double expected = area / (0.866 * target_ * target_);
    const double nodes = static_cast<double>(front_.alive_count);
    new_point_budget_ = static_cast<long>(std::min(4 * expected + 4 * nodes + 100, 1e9));
    max_steps_ = 3 * new_point_budget_ + 2 * static_cast<long>(nodes) + 100;
  }

  // --- The front ---------------------------------------------------------------------------

  const Vec2& pos(int node) const { return points_[front_.vertex[node]]; }

  // Interior angle α of the front at a node: from the edge to its successor counter-clockwise
  // to the edge to its predecessor.
  double angle(int n) const { return ccw_angle(pos(front_.next[n]) - pos(n), pos(front_.prev[n]) - pos(n)); }

  bool in_node_wedge(int n, const Vec2& p) const {
    return in_wedge(pos(n), pos(front_.next[n]), pos(front_.prev[n]), p);
  }

  double shortest_front_edge() const {
    double s = std::numeric_limits<double>::infinity();
    for (int n : front_.alive_nodes()) s = std::min(s, (pos(front_.next[n]) - pos(n)).norm());
    return s;
  }

  // Even-odd test against all front chains; the two sides of a bridge cancel.
  bool inside_front(const Vec2& p) const {
    bool inside = false;
    for (int n : front_.alive_nodes()) {
      const Vec2 &a = pos(n), &b = pos(front_.next[n]);
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        inside = !inside;
    }
    return inside;
  }

  // --- One step (Fig. 9) -------------------------------------------------------------------

  // Tries the nodes from the smallest angle up; only convex ones, as Fig. 9 assumes α_m < 180°.
  bool advance_once() {
    merge_distance_ = 0.5 * shortest_front_edge();  // the paper's merge threshold
    std::vector<std::pair<double, int>> order;
    for (int n : front_.alive_nodes()) order.emplace_back(angle(n), n);
    std::sort(order.begin(), order.end());
    for (const auto& [alpha, m] : order) {
      if (alpha >= kPi - kAngleEps) break;
      if (try_node(m, alpha)) return true;
    }
    return false;
  }

  bool try_node(int m, double alpha) {
    if (ears_only() || alpha <= kOneTriangleMax) return try_chain(m, {});  // Fig. 9(a)
    if (alpha > kTwoTrianglesMax && try_trisectors(m, alpha)) return true;  // Fig. 9(c)
    if (try_bisector(m, alpha)) return true;                                // Fig. 9(b)
    return try_chain(m, {});  // the simplest rule as the last resort
  }

  bool ears_only() const { return new_points_ >= new_point_budget_; }

  // Distance of a new point from ρ_m: the adjacent front edge length l, so that the new
  // triangles are near isosceles, blended half way towards the target so that the front's
  // edges approach the target edge length instead of copying the boundary's.
  double step_length(double l) const { return 0.5 * (l + target_); }

  // Fig. 9(b): triangles <ρ_{m-1}, ρ_m, ρ_new> and <ρ_m, ρ_{m+1}, ρ_new>, ρ_new on the bisector.
  bool try_bisector(int m, double alpha) {
    const int a = front_.prev[m], b = front_.next[m];
    const double h = step_length(0.5 * ((pos(a) - pos(m)).norm() + (pos(b) - pos(m)).norm()));
    const Vec2 p = pos(m) + h * rotate((pos(b) - pos(m)).normalized(), alpha / 2);
    return try_point(m, p, h, {});
  }

  // Fig. 9(c): three triangles with ρ_new1, ρ_new2 on the trisectors; each is merged with a
  // front vertex within the paper's merge distance. If this fails, the bisector rule follows.
  bool try_trisectors(int m, double alpha) {
    const int a = front_.prev[m], b = front_.next[m];
    const Vec2 ub = (pos(b) - pos(m)).normalized();
    const Vec2 pa = pos(m) + step_length((pos(a) - pos(m)).norm()) * rotate(ub, 2 * alpha / 3);
    const Vec2 pb = pos(m) + step_length((pos(b) - pos(m)).norm()) * rotate(ub, alpha / 3);
    const Slot sa = merged_or_new(m, pa, {}), sb = merged_or_new(m, pb, {});
    if (sa.node >= 0 && sb.node >= 0 && front_.vertex[sa.node] == front_.vertex[sb.node]) return false;
    return try_chain(m, {sa, sb});
  }

  // A new point p as the one-point chain at m: merged with the nearest front node if that is
  // within the merge distance, else p itself; if that fails, merged with the other front
  // nodes within h of p, nearest first.
  bool try_point(int m, const Vec2& p, double h, const std::vector<int>& exclude) {
    const std::vector<int> near = nodes_near(m, p, h, exclude);
    const bool close = !near.empty() && (pos(near[0]) - p).norm() < merge_distance_;
    if (!close && try_chain(m, {Slot{-1, p}})) return true;
    for (int q : near)
      if (try_chain(m, {Slot{q, Vec2::Zero()}})) return true;
    return false;
  }

  Slot merged_or_new(int m, const Vec2& p, const std::vector<int>& exclude) const {
    const std::vector<int> near = nodes_near(m, p, merge_distance_, exclude);
    return near.empty() ? Slot{-1, p} : Slot{near[0], Vec2::Zero()};
  }

  // Front nodes within r of p, nearest first, other than those of ρ_{m-1}, ρ_m, ρ_{m+1}
  // (merging with those would flatten a triangle).
  std::vector<int> nodes_near(int m, const Vec2& p, double r, const std::vector<int>& exclude) const {
    const std::array<int, 3> own = {front_.vertex[front_.prev[m]], front_.vertex[m], front_.vertex[front_.next[m]]};
    std::vector<std::pair<double, int>> found;
    for (int n : front_.alive_nodes()) {
      const int v = front_.vertex[n];
      if (std::find(own.begin(), own.end(), v) != own.end()) continue;
      if (std::find(exclude.begin(), exclude.end(), v) != exclude.end()) continue;
      const double d = (pos(n) - p).norm();
      if (d < r) found.emplace_back(d, n);
    }
    std::sort(found.begin(), found.end());
    std::vector<int> out;
    for (const auto& f : found) out.push_back(f.second);
    return out;
  }

  bool try_chain(int m, const Chain& chain) {
    if (!acceptable(m, chain)) return false;
    apply(m, chain);
    return true;
  }

  // --- Checks ------------------------------------------------------------------------------

  Vec2 slot_point(const Slot& s) const { return s.node >= 0 ? pos(s.node) : s.point; }

  Fan fan_of(int m, const Chain& chain) const {
    Fan f{pos(m), front_.vertex[m], {}, {}};
    auto add = [&](const Vec2& p, int id) {
      f.rim.push_back(p);
      f.rim_id.push_back(id);
    };
    const int b = front_.next[m], a = front_.prev[m];
    add(pos(b), front_.vertex[b]);
    for (int k = static_cast<int>(chain.size()) - 1; k >= 0; --k)
      add(slot_point(chain[k]), chain[k].node >= 0 ? front_.vertex[chain[k].node] : -1 - k);
    add(pos(a), front_.vertex[a]);
    return f;
  }

  bool acceptable(int m, const Chain& chain) const {
    const Fan fan = fan_of(m, chain);
    return triangles_sound(fan) && new_points_sound(m, chain) && wedges_kept(m, chain) &&
           clear_of_front(fan);
  }

  // Every new triangle counter-clockwise and not flat.
  bool triangles_sound(const Fan& f) const {
    for (std::size_t k = 0; k + 1 < f.rim.size(); ++k) {
      const Vec2 &p = f.centre, &q = f.rim[k], &r = f.rim[k + 1];
      const double longest = std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
      if (!(orient(p, q, r) > kFlatness * longest)) return false;
    }
    return true;
  }

  // New points inside the front and clear of its edges (other than ρ_m's two, which go).
  bool new_points_sound(int m, const Chain& chain) const {
    for (const Slot& s : chain) {
      if (s.node >= 0) continue;
      if (!inside_front(s.point)) return false;
      const double clearance = kClearance * (s.point - pos(m)).norm();
      for (int n : front_.alive_nodes()) {
        if (n == m || front_.next[n] == m) continue;
        if (segment_distance(s.point, pos(n), pos(front_.next[n])) < clearance) return false;
      }
    }
    return true;
  }

  // At ρ_{m-1}, ρ_{m+1} and at merged nodes the new edges leave into the node's own wedge,
  // in order, so the new triangles lie inside the front there (edges sharing a vertex are not
  // tested for crossing, so this is what keeps them from folding over the front).
  bool wedges_kept(int m, const Chain& chain) const {
    const int a = front_.prev[m], b = front_.next[m];
    std::vector<Vec2> path{pos(a)};
    for (const Slot& s : chain) path.push_back(slot_point(s));
    path.push_back(pos(b));
    if (!in_node_wedge(a, path[1]) || !in_node_wedge(b, path[path.size() - 2])) return false;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const int q = chain[k].node;
      if (q < 0) continue;
      const Vec2 out = pos(front_.next[q]) - pos(q);
      const double opening = ccw_angle(out, pos(front_.prev[q]) - pos(q));
      const double t_in = ccw_angle(out, path[k] - pos(q)), t_out = ccw_angle(out, path[k + 2] - pos(q));
      if (!(t_in > kAngleEps && t_in < t_out && t_out < opening - kAngleEps)) return false;
    }
    return true;
  }

  // No new edge touches a front edge away from their shared vertices, and no front vertex
  // lies in a new triangle (this also catches a whole front chain inside one).
  bool clear_of_front(const Fan& f) const {
    struct Edge {
      Vec2 p, q;
      int i, j;
    };
    std::vector<Edge> fresh;
    for (std::size_t k = 0; k + 1 < f.rim.size(); ++k) fresh.push_back({f.rim[k], f.rim[k + 1], f.rim_id[k], f.rim_id[k + 1]});
    for (std::size_t k = 1; k + 1 < f.rim.size(); ++k) fresh.push_back({f.centre, f.rim[k], f.centre_id, f.rim_id[k]});
    for (int n : front_.alive_nodes()) {
      const int u = front_.vertex[n], w = front_.vertex[front_.next[n]];
      for (const Edge& e : fresh)
        if (u != e.i && u != e.j && w != e.i && w != e.j && segments_touch(e.p, e.q, pos(n), pos(front_.next[n]), eps_))
          return false;
      for (std::size_t k = 0; k + 1 < f.rim.size(); ++k) {
        if (u == f.centre_id || u == f.rim_id[k] || u == f.rim_id[k + 1]) continue;
        if (in_closed_triangle(pos(n), f.centre, f.rim[k], f.rim[k + 1], eps_)) return false;
      }
    }
    return true;
  }

  // --- Taking the step ---------------------------------------------------------------------

  // Emits the fan and replaces m by the chain. At a merged node q the front splits: the chain
  // arrives at a copy of q that continues along q's old successor, and q itself goes on to
  // the chain's next entry (the two wedges left on either side of the new triangles).
  void apply(int m, const Chain& chain) {
    const int a = front_.prev[m], b = front_.next[m];
    std::vector<int> rim_vertex{front_.vertex[b]};
    std::vector<int> touched{a, b};
    int cur = a;
    std::vector<int> path_vertex{front_.vertex[a]};
    for (const Slot& s : chain) {
      if (s.node < 0) {
        points_.push_back(s.point);
        source_.push_back({});
        ++new_points_;
        const int n = front_.add(static_cast<int>(points_.size()) - 1);
        front_.link(cur, n);
        cur = n;
      } else {
        const int copy = front_.add(front_.vertex[s.node]);
        front_.link(copy, front_.next[s.node]);
        front_.link(cur, copy);
        touched.push_back(copy);
        cur = s.node;
      }
      touched.push_back(cur);
      path_vertex.push_back(front_.vertex[cur]);
    }
    front_.link(cur, b);
    path_vertex.push_back(front_.vertex[b]);
    for (std::size_t k = path_vertex.size() - 1; k > 0; --k)  // the fan from b back to a
      triangles_.push_back({front_.vertex[m], path_vertex[k], path_vertex[k - 1]});
    front_.kill(m);
    drop_closed(touched);
  }

  // Removes what a step closed: chains of one or two nodes, and spikes x → n → x, a front
  // edge now covered on both sides (the last of a split-off part, or of a bridge).
  void drop_closed(std::vector<int> nodes) {
    while (!nodes.empty()) {
      const int n = nodes.back();
      nodes.pop_back();
      if (!front_.alive[n]) continue;
      const int p = front_.prev[n], q = front_.next[n];
      if (p == n) {
        front_.kill(n);
      } else if (p == q) {
        front_.kill(n);
        front_.kill(p);
      } else if (front_.vertex[p] == front_.vertex[q]) {
        front_.link(p, front_.next[q]);
        front_.kill(n);
        front_.kill(q);
        nodes.push_back(p);
      }
    }
  }

  PlanarMesh result() const {
    PlanarMesh mesh;
    mesh.vertices.resize(static_cast<Eigen::Index>(points_.size()), 2);
    for (std::size_t i = 0; i < points_.size(); ++i) mesh.vertices.row(static_cast<Eigen::Index>(i)) = points_[i];
    mesh.triangles.resize(static_cast<Eigen::Index>(triangles_.size()), 3);
    for (std::size_t t = 0; t < triangles_.size(); ++t)
      for (int k = 0; k < 3; ++k) mesh.triangles(static_cast<Eigen::Index>(t), k) = triangles_[t][k];
    mesh.boundary_source = source_;
    return mesh;
  }

  const PolygonWithHoles& polygon_;
  const double target_;
  std::vector<int> loop_offset_;
  std::vector<Vec2> points_;  // mesh vertices: the polygon's, then the added ones
  std::vector<PlanarMesh::BoundarySource> source_;
  std::vector<std::array<int, 3>> triangles_;
  Front front_;
  double eps_ = 0;
  double merge_distance_ = 0;
  long new_points_ = 0, new_point_budget_ = 0, max_steps_ = 0;
};

// --- Delaunay flips ------------------------------------------------------------------------

std::uint64_t directed_key(int u, int v) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
}
std::uint64_t undirected_key(int u, int v) { return directed_key(std::min(u, v), std::max(u, v)); }

// The polygon's edges: consecutive boundary vertices of each loop, ordered by (edge, t).
std::unordered_set<std::uint64_t> polygon_edges(const PlanarMesh& mesh) {
  std::vector<std::vector<std::pair<std::pair<int, double>, int>>> loops;
  for (std::size_t v = 0; v < mesh.boundary_source.size(); ++v) {
    const auto& s = mesh.boundary_source[v];
    if (s.loop < 0) continue;
    if (loops.size() <= static_cast<std::size_t>(s.loop)) loops.resize(static_cast<std::size_t>(s.loop) + 1);
    loops[static_cast<std::size_t>(s.loop)].push_back({{s.edge, s.t}, static_cast<int>(v)});
  }
  std::unordered_set<std::uint64_t> edges;
  for (auto& loop : loops) {
    std::sort(loop.begin(), loop.end());
    for (std::size_t i = 0; loop.size() > 1 && i < loop.size(); ++i)
      edges.insert(undirected_key(loop[i].second, loop[(i + 1) % loop.size()].second));
  }
  return edges;
}

// The angle at w of triangle u v w.
double angle_at(const Vec2& w, const Vec2& u, const Vec2& v) {
  const Vec2 a = u - w, b = v - w;
  return std::atan2(std::abs(cross(a, b)), a.dot(b));
}

class Flipper {
 public:
  explicit Flipper(PlanarMesh& mesh) : mesh_(mesh), fixed_(polygon_edges(mesh)) {
    for (Eigen::Index t = 0; t < mesh_.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k) owner_[directed_key(corner(t, k), corner(t, k + 1))] = static_cast<int>(t);
  }

  void run() {
    std::vector<std::pair<int, int>> stack;
    for (const auto& [key, t] : owner_) stack.emplace_back(static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu));
    const double t = static_cast<double>(mesh_.triangles.rows());
    const double cap = 1000 + 200 * t + 0.5 * t * t;  // Lawson needs O(n²) flips at worst
    double flips = 0;
    while (!stack.empty()) {
      const auto [u, v] = stack.back();
      stack.pop_back();
      if (!flip_if_illegal(u, v, stack)) continue;
      if (++flips > cap) throw std::runtime_error("make_delaunay: edge flips do not converge");
    }
  }

 private:
  int corner(Eigen::Index t, int k) const { return mesh_.triangles(t, k % 3); }
  Vec2 point(int v) const { return mesh_.vertices.row(v).transpose(); }

  int owner(int u, int v) const {
    const auto it = owner_.find(directed_key(u, v));
    return it == owner_.end() ? -1 : it->second;
  }

  // The vertex after u→v in triangle t.
  int apex(int t, int u, int v) const {
    for (int k = 0; k < 3; ++k)
      if (corner(t, k) == u && corner(t, k + 1) == v) return corner(t, k + 2);
    return -1;
  }

  // Flips u–v if it is interior, not a polygon edge, and the angles opposite it sum to more
  // than π (the local Delaunay test); then its four outer edges are queued.
  bool flip_if_illegal(int u, int v, std::vector<std::pair<int, int>>& stack) {
    const int t1 = owner(u, v), t2 = owner(v, u);
    if (t1 < 0 || t2 < 0 || fixed_.count(undirected_key(u, v))) return false;
    const int w = apex(t1, u, v), x = apex(t2, v, u);
    const Vec2 pu = point(u), pv = point(v), pw = point(w), px = point(x);
    if (angle_at(pw, pu, pv) + angle_at(px, pu, pv) <= kPi + 1e-12) return false;
    if (!(orient(pw, pu, px) > 0 && orient(px, pv, pw) > 0)) return false;  // quad not convex
    owner_.erase(directed_key(u, v));
    owner_.erase(directed_key(v, u));
    mesh_.triangles.row(t1) << w, u, x;
    mesh_.triangles.row(t2) << x, v, w;
    owner_[directed_key(u, x)] = t1;
    owner_[directed_key(x, w)] = t1;
    owner_[directed_key(v, w)] = t2;
    owner_[directed_key(w, x)] = t2;
    stack.insert(stack.end(), {{u, x}, {x, v}, {v, w}, {w, u}});
    return true;
  }

  PlanarMesh& mesh_;
  std::unordered_set<std::uint64_t> fixed_;
  std::unordered_map<std::uint64_t, int> owner_;  // directed edge → its triangle
};

}  // namespace

PlanarMesh advancing_front(const PolygonWithHoles& polygon, const AdvancingFrontOptions& options) {
  check_input(polygon, options);
  PlanarMesh mesh = FrontMesher(polygon, options).run();
  if (options.delaunay_flips) make_delaunay(mesh);
  return mesh;
}

void make_delaunay(PlanarMesh& mesh) { Flipper(mesh).run(); }

}  // namespace isolayer::fill
