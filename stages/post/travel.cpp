#include "travel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "error.h"
#include "mesh_geometry.h"
#include "printed_part.h"

namespace isolayer::post {
namespace {

using Vec3 = Eigen::Vector3d;

// The passes of one layer patch, printed one after the other (Fig. 18's sub-layers).
struct PatchGroup {
  int order = 0;
  int patch = 0;
  std::vector<const path::Pass*> passes;
  const Vec3* start() const {
    for (const auto* p : passes)
      for (const auto& s : p->strokes)
        if (s.size() >= 2) return &s.positions.front();
    return nullptr;
  }
};

// Step 3: strictly increasing print position; the passes of a patch together, in j order.
std::vector<PatchGroup> group_passes(const path::Toolpath& tp, std::size_t patch_count) {
  std::vector<PatchGroup> groups;
  std::map<std::pair<int, int>, std::size_t> index;
  for (const auto& pass : tp.passes) {
    if (pass.patch < 0 || static_cast<std::size_t>(pass.patch) >= patch_count)
      throw InputError("toolpath: pass of patch " + std::to_string(pass.patch) + " but slice.h5 has " +
                       std::to_string(patch_count) + " patches");
    for (const auto& s : pass.strokes)
      if (s.axes.size() != s.size() || s.thickness.size() != s.size() || s.extrusion.size() != s.size())
        throw InputError("toolpath: a stroke of patch " + std::to_string(pass.patch) + " has arrays of different lengths");
    const auto key = std::make_pair(pass.order, pass.patch);
    auto [it, fresh] = index.emplace(key, groups.size());
    if (fresh) groups.push_back({pass.order, pass.patch, {}});
    groups[it->second].passes.push_back(&pass);
  }
  for (auto& g : groups)
    std::stable_sort(g.passes.begin(), g.passes.end(), [](auto* a, auto* b) { return a->pass < b->pass; });
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  return groups;
}

// Growth normals of a layer patch: its faces' normals, turned as a whole to the side its
// nozzle axes point to (the axis runs from the supporting point q' below to q, Fig. 14).
Points3 growth_normals(const TriangleMesh& mesh, const PatchGroup& g) {
  Vec3 up = Vec3::Zero();
  for (const auto* p : g.passes)
    for (const auto& s : p->strokes)
      for (const auto& a : s.axes) up += a;
  if (up.norm() < 1e-12) up = Vec3::UnitZ();
  Points3 n = face_normals(mesh);
  const Eigen::VectorXd area = face_areas(mesh);
  double agree = 0;
  for (Eigen::Index f = 0; f < n.rows(); ++f) agree += area(f) * n.row(f).dot(up);
  if (agree < 0) n = -n;
  return n;
}

class Planner {
 public:
  Planner(const TravelOptions& o, const std::vector<TriangleMesh>& meshes, const path::Toolpath& tp)
      : o_(o), meshes_(meshes), grid_(grid_options(o)) {
    add_base(tp);
  }

  MovePlan run(const path::Toolpath& tp) {
    std::vector<PatchGroup> groups = group_passes(tp, meshes_.size());
    for (std::size_t i = 0; i < groups.size();) {
      // Among the patches of this print position, the one starting nearest the nozzle next.
      std::size_t end = i;
      while (end < groups.size() && groups[end].order == groups[i].order) ++end;
      for (std::size_t k = i; k < end; ++k) {
        std::size_t best = k;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::size_t c = k; c < end; ++c) {
          const Vec3* s = groups[c].start();
          const double d = s && here_ ? (*s - here_->tip).squaredNorm() : 0;
          if (d < best_d) best_d = d, best = c;
        }
        std::rotate(groups.begin() + static_cast<long>(k), groups.begin() + static_cast<long>(best),
                    groups.begin() + static_cast<long>(best) + 1);
        print_group(groups[k]);
      }
      i = end;
    }
    if (here_) {
      push(Move::Kind::Travel, here_->tip + o_.lift_mm * here_->axis, here_->axis);
      plan_.stats.travel_length_mm += o_.lift_mm;
    }
    plan_.stats.filament_mm = e_ + (retracted_ ? o_.retract_mm : 0);
    return std::move(plan_);
  }

 private:
  struct Here {
    Vec3 tip, axis;
  };

  static slice::PrintedPartOptions grid_options(const TravelOptions& o) {
    slice::PrintedPartOptions g;
    g.voxel_size = o.voxel_mm;
    g.band = o.clearance_mm + 2 * o.voxel_mm;
    g.use_grid = o.use_grid;
    return g;
  }

  // The build plate under the part, a lift and the clearance wider than the strokes (travels
  // lift away from it, so farther out it never matters).
  void add_base(const path::Toolpath& tp) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& p : tp.passes)
      for (const auto& s : p.strokes)
        for (const auto& q : s.positions) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    if (!(lo.x() <= hi.x())) return;
    const double m = o_.lift_mm + o_.clearance_mm;
    TriangleMesh plate;
    plate.V.resize(4, 3);
    plate.V << lo.x() - m, lo.y() - m, 0, hi.x() + m, lo.y() - m, 0, hi.x() + m, hi.y() + m, 0, lo.x() - m, hi.y() + m, 0;
    plate.F.resize(2, 3);
    plate.F << 0, 1, 2, 0, 2, 3;
    grid_.add_surface(plate, Points3(Eigen::RowVector3d::UnitZ().replicate(2, 1)));
    top_ = 0;
  }

  void push(Move::Kind kind, const Vec3& tip, const Vec3& axis, double feed = 0) {
    Move m;
    m.kind = kind;
    m.tip = tip;
    m.axis = axis;
    m.e = e_;
    m.feed = feed;
    plan_.moves.push_back(m);
  }

  void set_retracted(bool r) {
    if (r == retracted_) return;
    retracted_ = r;
    e_ += r ? -o_.retract_mm : o_.retract_mm;
    push(Move::Kind::Retract, here_ ? here_->tip : Vec3::Zero(), here_ ? here_->axis : Vec3::UnitZ(), o_.retract_feed);
  }

  void print_group(const PatchGroup& g) {
    // The patch joins the grid before its first stroke: transits then keep clear of the strokes
    // of this layer already printed as well (and, conservatively, of those still to come).
    const TriangleMesh& mesh = meshes_[static_cast<std::size_t>(g.patch)];
    if (mesh.F.rows() > 0) {
      grid_.add_surface(mesh, growth_normals(mesh, g));
      top_ = std::max(top_, mesh.V.col(2).maxCoeff());
    }
    for (const auto* pass : g.passes) {
      Move mark;
      mark.kind = Move::Kind::Layer;
      if (here_) mark.tip = here_->tip, mark.axis = here_->axis;
      mark.e = e_;
      mark.layer = {pass->order, pass->delta, pass->patch, pass->pass, pass->pass_count};
      plan_.moves.push_back(mark);
      for (const auto& s : pass->strokes)
        if (s.size() >= 2) print_stroke(s);
    }
  }

  void print_stroke(const path::Stroke& s) {
    set_retracted(true);
    travel_to(s.positions.front(), s.axes.front().normalized());
    set_retracted(false);
    for (std::size_t i = 1; i < s.size(); ++i) {
      e_ += s.extrusion[i];
      plan_.stats.print_length_mm += (s.positions[i] - s.positions[i - 1]).norm();
      push(Move::Kind::Print, s.positions[i], s.axes[i].normalized(), o_.print_feed);
    }
    here_ = Here{s.positions.back(), s.axes.back().normalized()};
    ++plan_.stats.strokes;
  }

  // Every sampled point of the segment at least the clearance from printed material.
  bool clear(const Vec3& a, const Vec3& b) const {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / o_.sample_mm)));
    for (int i = 0; i <= n; ++i) {
      const slice::Thickness t = grid_.exact_distance(a + (b - a) * (static_cast<double>(i) / n));
      // Unsigned: the printed region is filled by layers less than two clearances apart, so
      // a segment through it comes within the clearance of one of them; the side of a far
      // open surface says nothing about being inside.
      if (t.found && std::abs(t.distance) < o_.clearance_mm) return false;
    }
    return true;
  }

  struct Waypoint {
    Vec3 tip, axis;
  };
  using Route = std::vector<Waypoint>;

  bool clear_route(const Route& route) const {
    for (std::size_t i = 1; i < route.size(); ++i)
      if (!clear(route[i - 1].tip, route[i].tip)) return false;
    return true;
  }

  // The waypoints from the lifted end of the last stroke to the lifted start of the next; the
  // axis turns on the way across, never while lifting or coming down.
  Route transit(const Here& a, const Here& b) {
    for (double h = o_.lift_mm; h <= o_.max_lift_mm * (1 + 1e-9); h *= 2) {
      const Route route = {{a.tip + h * a.axis, a.axis}, {b.tip + h * b.axis, b.axis}};
      if (clear_route(route)) {
        if (h > o_.lift_mm) ++plan_.stats.lifted_higher;
        plan_.stats.max_lift_mm = std::max(plan_.stats.max_lift_mm, h);
        return route;
      }
    }
    // Over the top: up above everything printed, across, and down again.
    const Vec3 a1 = a.tip + o_.lift_mm * a.axis, b1 = b.tip + o_.lift_mm * b.axis;
    const double z = std::max({top_, a1.z(), b1.z()}) + o_.clearance_mm + o_.lift_mm;
    const Route route = {{a1, a.axis}, {Vec3(a1.x(), a1.y(), z), a.axis}, {Vec3(b1.x(), b1.y(), z), b.axis}, {b1, b.axis}};
    ++plan_.stats.over_the_top;
    if (!clear_route(route)) ++plan_.stats.unresolved;
    plan_.stats.max_lift_mm = std::max(plan_.stats.max_lift_mm, z - std::min(a.tip.z(), b.tip.z()));
    return route;
  }

  void travel_to(const Vec3& tip, const Vec3& axis) {
    const Here to{tip, axis};
    const Route route = here_ ? transit(*here_, to) : Route{{tip + o_.lift_mm * axis, axis}};
    Vec3 at = here_ ? here_->tip : route.front().tip;
    for (const auto& w : route) {
      push(Move::Kind::Travel, w.tip, w.axis);
      plan_.stats.travel_length_mm += (w.tip - at).norm();
      at = w.tip;
    }
    push(Move::Kind::Travel, tip, axis);
    plan_.stats.travel_length_mm += (tip - at).norm();
    here_ = to;
    ++plan_.stats.travels;
  }

  const TravelOptions& o_;
  const std::vector<TriangleMesh>& meshes_;
  slice::PrintedPart grid_;
  MovePlan plan_;
  std::optional<Here> here_;
  double e_ = 0;
  bool retracted_ = false;
  double top_ = 0;
};

}  // namespace

MovePlan plan_moves(const path::Toolpath& toolpath, const std::vector<TriangleMesh>& patch_meshes, const TravelOptions& o) {
  Planner planner(o, patch_meshes, toolpath);
  return planner.run(toolpath);
}

}  // namespace isolayer::post
