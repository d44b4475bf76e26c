// Section 2.3's decomposition on the levels of the volume field (volume_field.h, issue 16).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "decomposition_steps.h"
#include "log.h"
#include "mesh_geometry.h"
#include "parallel_each.h"
#include "volume_field.h"
#include "volume_layers.h"

namespace isolayer::slice::detail {
using part::PrintedPart;

namespace {

// The layer patches of the volume field's level δ: the level set clipped to the part, split
// into its connected patches (level_pieces), each remeshed to the layer edge (in parallel).
std::vector<LayerPatch> volume_level(const LevelCubes& cubes, const LevelCubes& voxels, double delta,
                                     const DecompositionOptions& o) {
  const std::vector<TriangleMesh> pieces = level_pieces(cubes, voxels, delta, o.outside_tolerance, cubes.field().h);
  std::vector<LayerPatch> out(pieces.size());
  parallel_each(
      out.size(),
      [&](std::size_t i) {
        LayerPatch& p = out[i];
        p.delta = delta;
        p.mesh = remeshed_patch(pieces[i], o.fill.target_edge, o.outside_tolerance);
        p.on_boundary = boundary_vertices(p.mesh);
        p.oriented = true;
        // d_p: the area-weighted mean normal (up the field), for readers that want one direction.
        const Points3 n = face_normals(p.mesh);
        const Eigen::VectorXd a = face_areas(p.mesh);
        const Eigen::Vector3d g = (n.transpose() * a);
        if (g.norm() > 0) p.growth = g.normalized();
      },
      [&](std::size_t i) { return "volume level δ = " + std::to_string(delta) + ", patch " + std::to_string(i); });
  std::erase_if(out, [](const LayerPatch& p) { return p.mesh.F.rows() == 0; });
  return out;
}

// A level's thickness per unit of the field at each vertex, 1 / |∇u| (volume_field.h): with a
// rise the field's |∇| varies, and an interval Δ makes the layer Δ / |∇u| thick there.
std::vector<Eigen::VectorXd> thickness_per_unit(const VolumeField& vf, const std::vector<LayerPatch>& patches, double rise) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& p : patches) {
    Eigen::VectorXd& inverse = out.emplace_back(p.mesh.V.rows());
    tbb::parallel_for(Eigen::Index{0}, p.mesh.V.rows(), [&](Eigen::Index v) {
      const auto g = vf.gradient(p.mesh.V.row(v).transpose());
      // |∇u + λ e_z| >= 1 - λ where the field is smooth; less only across a crease, where the
      // differences straddle two fronts: bounded there, so that a crease vertex counts as a
      // falling one and not as a hole in the field.
      inverse(v) = 1 / std::max(g ? g->norm() : 1 + rise, 1 - rise);
    });
  }
  return out;
}

// Eq. 10's mean of the above over a level's vertices (in order: deterministic).
double mean_of(const std::vector<Eigen::VectorXd>& per_unit) {
  double sum = 0;
  Eigen::Index n = 0;
  for (const auto& x : per_unit) sum += x.sum(), n += x.size();
  return n ? sum / double(n) : 1;
}

// Section 2.3's decomposition on the volume field's levels. |∇u| = 1 makes Eq. 10 exact:
// levels Δ = u_top / round(u_top / τ0) apart are Δ thick (with the rise λ, volume_field.h, the
// step is τ0 (1 + λ): τ0 thick where the front rises, τ0 (1 + λ) / sqrt(1 + λ²) where it runs
// sideways, τ0 (1 + λ) / (1 - λ) falling, left to sub-layer passes); Eq. 11 still rectifies a level thinner
// than τ_l somewhere (where fronts meet, or near the part's surface, where the first-order
// field is least accurate), and what it cannot rectify is cut away as on surface layers.
}  // namespace

Decomposition decompose_volume(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                               const DecompositionOptions& o) {
  Decomposition d;
  d.method = LayerMethod::Volume;
  // Levels are extracted on every stride-th node, about the layer edge apart (volume_layers.h),
  // so the field must reach a coarse cube's diagonal beyond the part's surface.
  const int stride = std::max(1, static_cast<int>(std::floor(o.fill.target_edge / o.volume.voxel + 1e-9)));
  VolumeFieldOptions vo = o.volume;
  vo.outside_band = std::max(vo.outside_band, static_cast<int>(std::ceil(std::sqrt(3.0) * stride)) + 1);
  const VolumeField vf = solve_volume_field(field.mesh, field.base.z, vo);
  const LevelCubes cubes(vf, stride), voxels(vf, 1);
  // The field at the part's vertices (half of their grid corners lie outside, in the band).
  Eigen::VectorXd at_vertex(field.mesh.V.rows());
  tbb::parallel_for(Eigen::Index{0}, at_vertex.size(),
                    [&](Eigen::Index v) { at_vertex(v) = vf.sample(field.mesh.V.row(v).transpose()); });
  double top = cubes.max_inside();
  for (Eigen::Index v = 0; v < at_vertex.size(); ++v)
    if (std::isfinite(at_vertex(v))) top = std::max(top, at_vertex(v));
  d.volume = {vf.h, top, vo.rise, vf.inside_nodes, vf.seed_nodes, vf.unreached_nodes};
  // The last level lies a hair below the top, and so does a level on each flat face (flat_levels.h),
  // so that a flat top's level set is not cut away with the part's surface.
  const double hair = 0.05 * vf.h;
  const double last = top - hair;
  std::vector<FlatLevel> flats = flat_levels(field.mesh, at_vertex, o.flat_levels);
  for (FlatLevel& f : flats) f.value -= hair;
  const std::vector<double> stops = level_stops(flats, last, o.tau_min);
  d.flat_levels = stops.size() - 1;
  PrintedPart printed(o.grid);
  add_base(printed, field);
  Progress progress("volume layers", static_cast<long>(top * 1000));
  double delta = 0;
  double per_unit = 1 / (1 + vo.rise);  // over the base, where every front rises
  while (last - delta >= o.tau_min) {
    // Eq. 10 with |∇u| = 1: the gap to the next stop in round(gap / τ0) equal intervals.
    const double stop = *std::find_if(stops.begin(), stops.end(), [&](double s) { return s - delta >= o.tau_min; });
    // Eq. 10: the step that makes the level below τ0 thick on average, were it moved up whole
    // (τ0 itself with no rise; τ0 (1 + λ) over a level that rises everywhere).
    const double step = o.choice.target_thickness / per_unit;
    double interval = (stop - delta) / std::max(1.0, std::round((stop - delta) / step));
    LevelRecord record;
    std::vector<LayerPatch> patches;
    bool gave_up = false;
    for (int attempt = 0;; ++attempt) {
      patches = volume_level(cubes, voxels, delta + interval, o);
      measure(patches, printed);
      record.min_thickness = min_thickness(patches);
      if (attempt == 0) record.intersected = record.min_thickness < 0;
      if (record.min_thickness >= o.tau_min) break;
      // Eq. 11: Δδ' = Δδ · τ_l / τ_min, at most four times larger per rebuild, never past the
      // top, and never thicker than τ_u: the level is Δδ thick but where it is thin (where the
      // first-order field bunches its levels, by a reflex edge), and a thicker level would
      // leave the rest of the part to sub-layer passes; what stays thin is left to the next.
      const double factor = record.min_thickness > o.tau_min / 4 ? o.tau_min / record.min_thickness : 4.0;
      const double proposed = std::min({interval * factor, o.tau_max, stop - delta});
      if (attempt == o.max_rectifications || !(proposed > interval)) {
        gave_up = true;
        break;
      }
      interval = proposed;
      ++record.rectifications;
    }
    cut_away(patches, record, delta + interval, gave_up, d, o);
    if (patches.empty()) {  // nothing of this level is printed: the next one is a step higher
      ++d.empty_levels;
      delta += interval;
      continue;
    }
    d.passes_outside += passes_outside(patches, solid, o.tau_max, o.outside_tolerance);
    record.delta = delta + interval;
    record.interval = interval;
    delta += interval;
    if (vo.rise == 0) {  // |∇u| = 1: the layer is the interval thick
      accept(d, printed, record, patches, interval, o.tau_max);
    } else {
      const std::vector<Eigen::VectorXd> at_vertex_per_unit = thickness_per_unit(vf, patches, vo.rise);
      per_unit = mean_of(at_vertex_per_unit);
      accept(d, printed, record, patches, interval, o.tau_max, &at_vertex_per_unit);
    }
    progress.update(static_cast<long>(delta * 1000));
  }
  // A vertex the field does not reach lies in a feature thinner than a voxel (the cow's horn
  // tip at 0.3 mm): no interior node near it, so no level set runs through it.
  check_nothing_left(field, at_vertex, printed, delta, o.tau_max,
                     "no volume level above δ = " + std::to_string(delta) + " (the field's top is " + std::to_string(top) + " mm)",
                     [&](Eigen::Index v) {
                       if (std::isfinite(at_vertex(v))) return std::string();
                       return std::string(": the volume field does not reach that vertex, whose feature is thinner than its ") +
                              std::to_string(vf.h) + " mm voxel there (no interior voxel node beside it); choose a smaller " +
                              "slice.volume_voxel_mm (" + std::to_string(0.5 * vf.h) + " or less), or thicken the feature";
                     },
                     // No interior node among a vertex's grid corners: the feature there is
                     // thinner than a voxel's diagonal; narrower than a bead too, no bead lays it.
                     [&](Eigen::Index v) { return !std::isfinite(at_vertex(v)) && std::sqrt(3.0) * vf.h < o.bead_width; },
                     &d.too_thin);
  return d;
}

}  // namespace isolayer::slice::detail
