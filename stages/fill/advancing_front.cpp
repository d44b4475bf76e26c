// The paper's planar triangulation (Section 2.2, Fig. 9): the polygon's boundary is the
// initial front; at the front's smallest angle α_m one, two or three triangles are cut off
// and the front moves inward until it closes; Lawson flips (delaunay_flips.cpp) then make
// the mesh Delaunay.
// Holes are first joined to the outer boundary by bridges, so the front starts as a single
// closed chain (a weakly simple polygon) and ears always exist.
//
// Robustness comes from checking every step before taking it: the new triangles must be
// counter-clockwise and non-degenerate, their new edges must not touch the front, no front
// vertex may lie in them, and new points must lie inside the front. When a rule of Fig. 9
// fails the check, the next option is tried: another merge, the simpler rule, the next
// smallest angle. The plain triangle of Fig. 9(a) at an ear always passes (every simple
// polygon has an ear), so the front always advances; a budget on the steps that add points
// or merge, after which only ears are cut (each removing a front node), bounds the work.
#include "advancing_front.h"
#include "planar_predicates.h"
#include "segment_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace isolayer::fill {
namespace {

using namespace planar;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Fig. 9's thresholds on the smallest front angle α_m.
constexpr double kOneTriangleMax = 80 * kDeg;   // (a): close α_m with one triangle
constexpr double kTwoTrianglesMax = 130 * kDeg;  // (b): two, new point on the bisector; (c) above
// A triangle is degenerate when twice its area is below this times its longest edge squared
// (its smallest angle is then below about 1e-10 rad).
constexpr double kFlatness = 1e-10;
// A new point closer than this times its distance to ρ_m to a front edge would make a sliver
// at the next step; it is merged with a front vertex instead.
constexpr double kClearance = 0.4;
// How far each new front edge moves from the old edge length towards the target (0..1).
constexpr double kBlend = 0.5;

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
// vertex where the front has split in two); each node has its own wedge. Node n's edge goes
// to next[n]. Besides the chains the front keeps what a step asks for: its nodes by angle,
// its edge lengths, and its edges in a grid; `link` and `kill` keep them up to date.
class Front {
 public:
  std::vector<int> vertex, prev, next;
  std::vector<char> alive;
  int alive_count = 0;

  Front() = default;
  Front(const std::vector<Vec2>* points, SegmentGrid grid) : points_(points), grid_(std::move(grid)) {}

  int add(int v) {
    vertex.push_back(v);
    prev.push_back(-1);
    next.push_back(-1);
    alive.push_back(1);
    edge_length_.push_back(-1);
    angle_.push_back(-1);
    ++alive_count;
    const int n = static_cast<int>(vertex.size()) - 1;
    live_.push_back(n);
    return n;
  }

  void link(int a, int b) {
    drop_edge(a);
    next[a] = b;
    prev[b] = a;
    edge_length_[a] = (pos(b) - pos(a)).norm();
    lengths_.insert(edge_length_[a]);
    grid_.insert(a, pos(a), pos(b));
    changed_.push_back(a);
    changed_.push_back(b);
  }

  void kill(int n) {
    drop_edge(n);
    if (alive[n]) --alive_count;
    alive[n] = 0;
    stale_ = true;
    changed_.push_back(n);
  }

  const Vec2& pos(int n) const { return (*points_)[vertex[n]]; }

  // Interior angle α at a node: from its edge out counter-clockwise to its edge in.
  double angle(int n) const { return ccw_angle(pos(next[n]) - pos(n), pos(prev[n]) - pos(n)); }

  // The live nodes ordered by angle, smallest first.
  const std::set<std::pair<double, int>>& by_angle() {
    for (int n : changed_) {
      if (angle_[n] >= 0) by_angle_.erase({angle_[n], n});
      angle_[n] = -1;
      if (!alive[n] || prev[n] < 0 || next[n] < 0) continue;
      angle_[n] = angle(n);
      by_angle_.insert({angle_[n], n});
    }
    changed_.clear();
    return by_angle_;
  }

  double shortest_edge() const { return lengths_.empty() ? 0.0 : *lengths_.begin(); }

  // Nodes whose edges may come near the box [lo, hi].
  std::vector<int> edges_near(const Vec2& lo, const Vec2& hi) const { return grid_.near(lo, hi); }

  const std::vector<int>& alive_nodes() const {
    if (stale_) std::erase_if(live_, [&](int n) { return !alive[n]; });
    stale_ = false;
    return live_;
  }

 private:
  void drop_edge(int a) {
    if (edge_length_[a] < 0) return;
    lengths_.erase(lengths_.find(edge_length_[a]));
    grid_.erase(a, pos(a), pos(next[a]));
    edge_length_[a] = -1;
  }

  const std::vector<Vec2>* points_ = nullptr;
  SegmentGrid grid_;
  std::vector<double> edge_length_, angle_;  // -1: none
  std::multiset<double> lengths_;
  std::set<std::pair<double, int>> by_angle_;
  std::vector<int> changed_;  // nodes whose angle is to be recomputed
  mutable std::vector<int> live_;
  mutable bool stale_ = false;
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
    lo_ = lo;
    hi_ = hi;
  }

  // Grid cells of about the target edge, so that a step's checks visit a few cells; larger
  // if that would make far more cells than the mesh will have vertices.
  SegmentGrid make_grid() const {
    const Vec2 size = hi_ - lo_;
    const double max_cells = 4.0 * (static_cast<double>(points_.size()) + size.prod() / (target_ * target_)) + 1024;
    const double cell = std::max({target_, std::sqrt(size.prod() / std::min(max_cells, 4e6)), 1e-6 * size.norm()});
    return SegmentGrid(lo_ - Vec2::Constant(cell), hi_ + Vec2::Constant(cell), cell);
  }

  int loop_size(int l) const { return static_cast<int>(polygon_.loops[l].rows()); }
  int loop_vertex(int l, int i) const { return loop_offset_[l] + (i % loop_size(l) + loop_size(l)) % loop_size(l); }

  void build_front() {
    front_ = Front(&points_, make_grid());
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
    std::vector<int> nodes = front_.alive_nodes();  // a copy: the splice adds nodes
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

  // The front becomes ... V, bridge points, M, the hole in its order, M, bridge points back,
  // V ... . The bridge is divided into pieces of at most the target length (interior
  // vertices, shared by both sides): a long front edge would otherwise stay one long mesh
  // edge, since the front only grows from its vertices.
  void splice_hole(int v, int hole, int m) {
    const int after = front_.next[v];
    const int vm = loop_vertex(hole, m);
    const std::vector<int> bridge = bridge_points(points_[front_.vertex[v]], points_[vm]);
    std::vector<int> chain(bridge);
    for (int i = 0; i <= loop_size(hole); ++i) chain.push_back(loop_vertex(hole, m + i));
    chain.insert(chain.end(), bridge.rbegin(), bridge.rend());
    chain.push_back(front_.vertex[v]);
    int cur = v;
    for (int vertex : chain) {
      const int n = front_.add(vertex);
      front_.link(cur, n);
      cur = n;
    }
    front_.link(cur, after);
  }

  // New interior vertices dividing the segment from p to q evenly, none of it longer than
  // the target.
  std::vector<int> bridge_points(Vec2 p, Vec2 q) {  // copies: points_ grows here
    const int pieces = static_cast<int>(std::ceil((q - p).norm() / target_ - 1e-9));
    std::vector<int> ids;
    for (int k = 1; k < pieces; ++k) {
      ids.push_back(static_cast<int>(points_.size()));
      points_.push_back(p + (q - p) * (static_cast<double>(k) / pieces));
      source_.push_back({});
    }
    return ids;
  }

  // An advancing front at edge length t adds about one point per √3/2 t² of area; four
  // times that plus four per boundary node is a generous budget for the steps of Fig. 9(b)
  // and (c). Beyond it only ears are cut. Each such step adds at most two nodes and each ear
  // removes one, so the hard bound on all steps below is never reached by a simple polygon.
  void set_budgets() {
    double area = 0;
    for (const Points2& loop : polygon_.loops) area += signed_area(loop);
    const double expected = area / (0.866 * target_ * target_);
    const double nodes = static_cast<double>(front_.alive_count);
    rule_step_budget_ = static_cast<long>(std::min(4 * expected + 4 * nodes + 100, 1e9));
    max_steps_ = 3 * rule_step_budget_ + 2 * static_cast<long>(nodes) + 100;
  }

  // --- The front ---------------------------------------------------------------------------

  const Vec2& pos(int node) const { return front_.pos(node); }

  bool in_node_wedge(int n, const Vec2& p) const {
    return in_wedge(pos(n), pos(front_.next[n]), pos(front_.prev[n]), p);
  }

  // --- One step (Fig. 9) -------------------------------------------------------------------

  // Tries the nodes from the smallest angle up; only convex ones, as Fig. 9 assumes α_m < 180°.
  bool advance_once() {
    merge_distance_ = 0.5 * front_.shortest_edge();  // the paper's merge threshold
    for (const auto& [alpha, m] : front_.by_angle()) {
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

  bool ears_only() const { return rule_steps_ >= rule_step_budget_; }

  // Distance of a new point from ρ_m, for a new triangle with angle beta at ρ_m and an
  // adjacent front edge of length l: chosen so that its new front edge has the length d, the
  // front edge blended towards the target (the front's edges then approach the target edge
  // length instead of shrinking as the front turns, and the triangle is isosceles when
  // d = l). If d is too short to be reached, the foot of the perpendicular is used.
  double step_length(double l, double beta) const {
    const double d = l + kBlend * (target_ - l);
    const double s = l * std::sin(beta);
    return l * std::cos(beta) + std::sqrt(std::max(d * d - s * s, 0.0));
  }

  // Fig. 9(b): triangles <ρ_{m-1}, ρ_m, ρ_new> and <ρ_m, ρ_{m+1}, ρ_new>, ρ_new on the bisector.
  bool try_bisector(int m, double alpha) {
    const int a = front_.prev[m], b = front_.next[m];
    const double h = step_length(0.5 * ((pos(a) - pos(m)).norm() + (pos(b) - pos(m)).norm()), alpha / 2);
    const Vec2 p = pos(m) + h * rotate((pos(b) - pos(m)).normalized(), alpha / 2);
    return try_point(m, p, h);
  }

  // Fig. 9(c): three triangles with ρ_new1, ρ_new2 on the trisectors; each is merged with a
  // front vertex within the paper's merge distance. If this fails, the bisector rule follows.
  bool try_trisectors(int m, double alpha) {
    const int a = front_.prev[m], b = front_.next[m];
    const Vec2 ub = (pos(b) - pos(m)).normalized();
    const Vec2 pa = pos(m) + step_length((pos(a) - pos(m)).norm(), alpha / 3) * rotate(ub, 2 * alpha / 3);
    const Vec2 pb = pos(m) + step_length((pos(b) - pos(m)).norm(), alpha / 3) * rotate(ub, alpha / 3);
    const Slot sa = merged_or_new(m, pa), sb = merged_or_new(m, pb);
    if (sa.node >= 0 && sb.node >= 0 && front_.vertex[sa.node] == front_.vertex[sb.node]) return false;
    return try_chain(m, {sa, sb});
  }

  // A new point p as the one-point chain at m: merged with the nearest front node if that is
  // within the merge distance, else p itself; if that fails, merged with the other front
  // nodes within h of p, nearest first.
  bool try_point(int m, const Vec2& p, double h) {
    const std::vector<int> near = nodes_near(m, p, h);
    const bool close = !near.empty() && (pos(near[0]) - p).norm() < merge_distance_;
    if (!close && try_chain(m, {Slot{-1, p}})) return true;
    for (int q : near)
      if (try_chain(m, {Slot{q, Vec2::Zero()}})) return true;
    return false;
  }

  Slot merged_or_new(int m, const Vec2& p) const {
    const std::vector<int> near = nodes_near(m, p, merge_distance_);
    return near.empty() ? Slot{-1, p} : Slot{near[0], Vec2::Zero()};
  }

  // Front nodes within r of p, nearest first, other than those of ρ_{m-1}, ρ_m, ρ_{m+1}
  // (merging with those would flatten a triangle).
  std::vector<int> nodes_near(int m, const Vec2& p, double r) const {
    const std::array<int, 3> own = {front_.vertex[front_.prev[m]], front_.vertex[m], front_.vertex[front_.next[m]]};
    std::vector<std::pair<double, int>> found;
    for (int n : front_.edges_near(p - Vec2::Constant(r), p + Vec2::Constant(r))) {
      const int v = front_.vertex[n];
      if (std::find(own.begin(), own.end(), v) != own.end()) continue;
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
  // Inside: the spoke ρ_m→p leaves ρ_m into its wedge and, by clear_of_front, crosses no
  // front edge, so p is in the region the front bounds (an exact, local stand-in for a
  // point-in-polygon test over the whole front).
  bool new_points_sound(int m, const Chain& chain) const {
    for (const Slot& s : chain) {
      if (s.node >= 0) continue;
      if (!in_node_wedge(m, s.point)) return false;
      const double clearance = kClearance * (s.point - pos(m)).norm();
      const Vec2 reach = Vec2::Constant(clearance);
      for (int n : front_.edges_near(s.point - reach, s.point + reach)) {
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
    std::vector<Slot> path{{front_.prev[m], Vec2::Zero()}};  // ρ_{m-1}, the chain, ρ_{m+1}
    path.insert(path.end(), chain.begin(), chain.end());
    path.push_back({front_.next[m], Vec2::Zero()});
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (path[k].node < 0) continue;
      const Slot* in = k > 0 ? &path[k - 1] : nullptr;  // ρ_{m-1} keeps its edge in
      const Slot* out = k + 1 < path.size() ? &path[k + 1] : nullptr;  // ρ_{m+1} its edge out
      if (!fits_wedge(path[k].node, in, out)) return false;
    }
    return true;
  }

  // The new edges at front node q, in from `in` and out to `out`, lie strictly inside q's
  // wedge, `in` before `out` counter-clockwise from q's edge out. A new edge may lie on a side
  // of the wedge only if it is that front edge reversed: it then closes it.
  bool fits_wedge(int q, const Slot* in, const Slot* out) const {
    const Vec2 edge_out = pos(front_.next[q]) - pos(q);
    const double opening = ccw_angle(edge_out, pos(front_.prev[q]) - pos(q));
    auto inside = [&](double t) { return t > kAngleEps && t < opening - kAngleEps; };
    const bool in_closes = in && in->node >= 0 && same_vertex(in->node, front_.next[q]);
    const bool out_closes = out && out->node >= 0 && same_vertex(out->node, front_.prev[q]);
    const double t_in = in ? ccw_angle(edge_out, slot_point(*in) - pos(q)) : opening;
    const double t_out = out ? ccw_angle(edge_out, slot_point(*out) - pos(q)) : 0.0;
    if (in && !in_closes && !inside(t_in)) return false;
    if (out && !out_closes && !inside(t_out)) return false;
    return !(in && out && !in_closes && !out_closes) || t_in < t_out;
  }

  bool same_vertex(int n1, int n2) const { return front_.vertex[n1] == front_.vertex[n2]; }

  // No new edge touches a front edge away from their shared vertices, and no front vertex
  // lies in a new triangle (this also catches a whole front chain inside one). Only front
  // edges near the fan can touch it, and each vertex starts an edge, so the grid suffices.
  bool clear_of_front(const Fan& f) const {
    struct Edge {
      Vec2 p, q;
      int i, j;
    };
    std::vector<Edge> fresh;
    for (std::size_t k = 0; k + 1 < f.rim.size(); ++k) fresh.push_back({f.rim[k], f.rim[k + 1], f.rim_id[k], f.rim_id[k + 1]});
    for (std::size_t k = 1; k + 1 < f.rim.size(); ++k) fresh.push_back({f.centre, f.rim[k], f.centre_id, f.rim_id[k]});
    Vec2 lo = f.centre, hi = f.centre;
    for (const Vec2& p : f.rim) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec2 pad = Vec2::Constant(2 * eps_);
    for (int n : front_.edges_near(lo - pad, hi + pad)) {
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
    std::vector<int> touched{a, b};
    int cur = a;
    std::vector<int> path_vertex{front_.vertex[a]};
    for (const Slot& s : chain) {
      if (s.node < 0) {
        points_.push_back(s.point);
        source_.push_back({});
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
    if (!chain.empty()) ++rule_steps_;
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
  Vec2 lo_ = Vec2::Zero(), hi_ = Vec2::Zero();  // the polygon's bounding box
  double eps_ = 0;
  double merge_distance_ = 0;
  long rule_steps_ = 0, rule_step_budget_ = 0, max_steps_ = 0;
};

}  // namespace

PlanarMesh advancing_front(const PolygonWithHoles& polygon, const AdvancingFrontOptions& options) {
  check_input(polygon, options);
  PlanarMesh mesh = FrontMesher(polygon, options).run();
  if (options.delaunay_flips) make_delaunay(mesh);
  return mesh;
}

}  // namespace isolayer::fill
