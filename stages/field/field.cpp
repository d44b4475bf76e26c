#include "field.h"

#include <cmath>
#include <limits>

#include "error.h"
#include "mesh_io.h"

namespace isolayer::field {

std::vector<int> base_vertices(const BaseRegion& base) {
  std::vector<int> v;
  for (std::size_t i = 0; i < base.vertex_is_base.size(); ++i)
    if (base.vertex_is_base[i]) v.push_back(static_cast<int>(i));
  return v;
}

namespace {

std::string size_text(const Eigen::RowVector3d& size) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.4g x %.4g x %.4g mm", size(0), size(1), size(2));
  return buf;
}

// Why a part of `size` (mm, x y z) is not printable as it is, or empty.
std::string size_problem(const Eigen::RowVector3d& size, const FieldOptions& o) {
  char buf[256];
  for (int k = 0; k < 3; ++k)
    if (size(k) > o.build_volume_mm[static_cast<std::size_t>(k)]) {
      std::snprintf(buf, sizeof buf, "larger than the build volume %.4g x %.4g x %.4g mm (field.build_volume_mm)",
                    o.build_volume_mm[0], o.build_volume_mm[1], o.build_volume_mm[2]);
      return buf;
    }
  if (size(2) < o.min_height_mm) {
    std::snprintf(buf, sizeof buf, "lower than one layer (process.tau_min_mm = %.4g mm)", o.min_height_mm);
    return buf;
  }
  if (std::max(size(0), size(1)) < o.min_base_mm) {
    std::snprintf(buf, sizeof buf, "its base narrower than two beads (2 process.step_over_mm = %.4g mm)", o.min_base_mm);
    return buf;
  }
  return {};
}

// Rounds down to two significant digits (a scale that fits stays one that fits).
double round_down_2(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 1);
  return std::floor(x / unit + 1e-9) * unit;
}

// A part whose size makes no sense for the machine is almost always in the wrong unit
// (PrusaSlicer asks the same): refused with the scale that makes it printable.
void check_part_size(const TriangleMesh& m, const FieldOptions& o, const std::string& what) {
  if (!o.check_size) return;
  const Eigen::RowVector3d size = m.V.colwise().maxCoeff() - m.V.colwise().minCoeff();
  const std::string problem = size_problem(size, o);
  if (problem.empty()) return;
  std::string hint;
  char buf[256];
  const bool too_large = problem.starts_with("larger");
  if (too_large) {
    double fit = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) fit = std::min(fit, o.build_volume_mm[static_cast<std::size_t>(k)] / size(k));
    const double factor = round_down_2(fit);
    std::snprintf(buf, sizeof buf, "to print it smaller, --set field.scale=%g makes it %s", o.scale * factor,
                  size_text(size * factor).c_str());
    hint = buf;
  } else {
    for (const auto& [factor, unit] : {std::pair{1000.0, "metres"}, std::pair{25.4, "inches"}})
      if (size_problem(size * factor, o).empty()) {
        std::snprintf(buf, sizeof buf, "drawn in %s? --set field.scale=%g makes it %s", unit, o.scale * factor,
                      size_text(size * factor).c_str());
        hint = buf;
        break;
      }
    if (hint.empty()) hint = "drawn in another unit? --set field.scale=1000 for metres, 25.4 for inches";
  }
  throw InputError(what + ": the part is " + size_text(size) + ", " + problem + "; " + hint +
                   " (field.check_size=false plans it as it is)");
}

// Moves the lowest point to z = 0 and records it in the transform.
void drop_to_base_plane(TriangleMesh& m, Eigen::Matrix4d& transform) {
  const double z_min = m.V.col(2).minCoeff();
  m.V.col(2).array() -= z_min;
  transform(2, 3) -= z_min;
}

// Puts base vertices exactly on z = 0: remeshing and float input leave them within
// rounding of it, and δ*'s zero set must be exact.
void snap_base(TriangleMesh& m, const BaseRegion& base) {
  for (std::size_t i = 0; i < base.vertex_is_base.size(); ++i)
    if (base.vertex_is_base[i]) m.V(static_cast<Eigen::Index>(i), 2) = 0.0;
}

// One line saying what remeshing did, and where and why it kept the input.
std::string remesh_note(const RemeshReport& rr) {
  char note[512];
  if (rr.kept_input) {
    std::snprintf(note, sizeof note,
                  "remeshing kept the mesh as given: %d remeshings of %zu faces (%zu too long or thin) to edge %.3g mm "
                  "all failed the checks (first: %zu crossing face pairs, %zu points beyond the tolerance)",
                  rr.attempts, rr.faces_kept, rr.faces_needing, rr.target_edge, rr.first_crossing_pairs, rr.first_far_points);
    return note;
  }
  std::snprintf(note, sizeof note,
                "remeshed %zu faces (%zu too long or thin) to edge %.3g mm: %zu -> %zu faces, within %.3g mm of the input",
                rr.faces_remeshed, rr.faces_needing, rr.target_edge, rr.faces_before, rr.faces_after, rr.hausdorff_mm);
  std::string out = note;
  if (rr.faces_kept) {
    std::snprintf(note, sizeof note,
                  "; %zu faces in %zu regions kept as given after %d remeshings (the first had %zu crossing face pairs, "
                  "%zu points beyond the tolerance)",
                  rr.faces_kept, rr.regions_kept, rr.attempts, rr.first_crossing_pairs, rr.first_far_points);
    out += note;
  }
  return out;
}

}  // namespace

FieldResult compute_field(const TriangleMesh& input, const FieldOptions& o, const std::string& what) {
  FieldResult r;
  r.transform = orientation_transform(o.rotate_deg, o.scale);
  TriangleMesh m = transformed(input, r.transform);
  if (o.rotate_deg != std::array<double, 3>{0, 0, 0} || o.scale != 1.0) r.notes.push_back("rotated and scaled");
  if (o.cut_base_z) {
    m = cut_below(m, *o.cut_base_z, what);
    r.cut = true;
    r.notes.push_back("cut at z = " + std::to_string(*o.cut_base_z) + " and capped");
    // Here, before remeshing: what the cut made is what remeshing must not break.
    check_solid(m, what + " (after cutting at z = " + std::to_string(*o.cut_base_z) + ")");
  }
  drop_to_base_plane(m, r.transform);
  check_part_size(m, o, what);
  (void)find_base(m, o.base, what);  // fail fast, before remeshing

  if (o.remesh != RemeshMode::Never) {
    const std::vector<bool> need = faces_needing_remesh(m, o.remesh_options);
    const bool any = std::find(need.begin(), need.end(), true) != need.end();
    if (o.remesh == RemeshMode::Always || any) {
      RemeshOptions ro = o.remesh_options;
      ro.base = o.base;
      // The result is checked inside (check_remeshed) or is m itself: valid either way.
      m = remeshed(m, ro, o.remesh == RemeshMode::Always, r.remesh);
      r.notes.push_back(remesh_note(r.remesh));
      if (r.remesh.degenerate_removed && !r.remesh.kept_input)
        r.notes.push_back("removed " + std::to_string(r.remesh.degenerate_removed) + " zero-area faces");
    }
  }
  if (r.remesh.faces_remeshed == 0) r.remesh.faces_before = r.remesh.faces_after = static_cast<std::size_t>(m.F.rows());

  r.base = find_base(m, o.base, what);
  snap_base(m, r.base);
  const std::vector<int> sources = base_vertices(r.base);
  r.method = o.method;
  switch (o.method) {
    case FieldMethod::Heat: r.delta = heat_geodesics(m, sources, o.heat); break;
    case FieldMethod::Exact: r.delta = exact_geodesics(m, sources); break;
    case FieldMethod::Height: r.delta = m.V.col(2); break;
  }
  for (int v : sources) r.delta(v) = 0.0;
  if (!r.delta.allFinite()) throw std::runtime_error("the geodesic field has non-finite values");
  r.delta_max = r.delta.maxCoeff();
  r.normals = vertex_normals(m);
  r.mesh = std::move(m);
  return r;
}

}  // namespace isolayer::field
