#include "decomposition.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "harmonic.h"
#include "log.h"
#include "mesh_geometry.h"
#include "parallel_each.h"

namespace isolayer::slice {
namespace {

// Unit face normals turned to the growth side.
Points3 growth_normals(const TriangleMesh& mesh, const Eigen::Vector3d& growth) {
  Points3 n = face_normals(mesh);
  for (Eigen::Index f = 0; f < n.rows(); ++f)
    if (n.row(f).dot(growth) < 0) n.row(f) = -n.row(f);
  return n;
}

// Cuts away the faces of a patch that touch a vertex below printed material (negative
// thickness) and the vertices left unused; returns the faces removed.
std::size_t trim_inside_printed(LayerPatch& p) {
  std::vector<int> kept_faces;
  for (Eigen::Index f = 0; f < p.mesh.F.rows(); ++f)
    if (p.thickness(p.mesh.F(f, 0)) >= 0 && p.thickness(p.mesh.F(f, 1)) >= 0 && p.thickness(p.mesh.F(f, 2)) >= 0)
      kept_faces.push_back(static_cast<int>(f));
  const std::size_t removed = static_cast<std::size_t>(p.mesh.F.rows()) - kept_faces.size();
  if (removed == 0) return 0;
  std::vector<int> new_index(static_cast<std::size_t>(p.mesh.V.rows()), -1);
  int n = 0;
  for (int f : kept_faces)
    for (int k = 0; k < 3; ++k)
      if (int& id = new_index[static_cast<std::size_t>(p.mesh.F(f, k))]; id < 0) id = n++;
  LayerPatch out = p;
  out.mesh.V.resize(n, 3);
  out.support.resize(n, 3);
  out.thickness.resize(n);
  for (std::size_t v = 0; v < new_index.size(); ++v) {
    const int i = new_index[v];
    if (i < 0) continue;
    out.mesh.V.row(i) = p.mesh.V.row(static_cast<Eigen::Index>(v));
    out.support.row(i) = p.support.row(static_cast<Eigen::Index>(v));
    out.thickness(i) = p.thickness(static_cast<Eigen::Index>(v));
  }
  out.mesh.F.resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  for (std::size_t i = 0; i < kept_faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mesh.F(static_cast<Eigen::Index>(i), k) = new_index[static_cast<std::size_t>(p.mesh.F(kept_faces[i], k))];
  out.on_boundary = boundary_vertices(out.mesh);
  out.clipped = true;
  p = std::move(out);
  return removed;
}

// The layer patches of one level: fill, harmonic map, clip to the part (patches in parallel).
std::vector<LayerPatch> build_level(const contours::Level& level, const harmonic::SolidClipper& solid,
                                    const DecompositionOptions& o) {
  std::vector<LayerPatch> out(level.patches.size());
  parallel_each(
      out.size(),
      [&](std::size_t i) {
        const auto& patch = level.patches[i];
        std::vector<Points3> loops;
        for (int l : patch.loops) loops.push_back(level.contour.loops[static_cast<std::size_t>(l)].points);
        const fill::FilledPatch f = fill::fill_patch(loops, patch.frame.dp, o.fill);
        LayerPatch& p = out[i];
        p.delta = level.delta;
        p.growth = f.frame.dp;
        p.mesh = harmonic::harmonic_layer(f.planar, f.position, f.on_boundary);
        p.on_boundary = f.on_boundary;
        if (solid.outside_vertices(p.mesh, p.on_boundary, o.outside_tolerance) > 0) {
          // Clipping renumbers vertices: the boundary is then the clipped mesh's border.
          p.mesh = solid.clipped(p.mesh, o.outside_tolerance);
          p.clipped = true;
          p.on_boundary = boundary_vertices(p.mesh);
        }
      },
      [&](std::size_t i) { return "level δ = " + std::to_string(level.delta) + ", patch " + std::to_string(i); });
  return out;
}

// Per vertex the signed distance to what is printed (parallel over vertices).
void measure(std::vector<LayerPatch>& patches, const PrintedPart& printed) {
  for (auto& p : patches) {
    p.thickness.resize(p.mesh.V.rows());
    p.support.resize(p.mesh.V.rows(), 3);
    tbb::parallel_for(Eigen::Index{0}, p.mesh.V.rows(), [&](Eigen::Index v) {
      const Thickness t = printed.exact_distance(p.mesh.V.row(v).transpose());
      p.thickness(v) = t.distance;
      p.support.row(v) = t.closest.transpose();
    });
  }
}

double min_thickness(const std::vector<LayerPatch>& patches) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : patches)
    if (p.thickness.size()) m = std::min(m, p.thickness.minCoeff());
  return m;
}

double max_thickness(const std::vector<LayerPatch>& patches) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& p : patches)
    if (p.thickness.size()) m = std::max(m, p.thickness.maxCoeff());
  return m;
}

// Sub-layer passes (Fig. 18) and HT ratios (Eq. 1) once a level is final. `layer_thickness`
// is the layer's nominal thickness τ: Eq. 10's mean for curved layers, the spacing for planar.
void finish(std::vector<LayerPatch>& patches, int order, double tau_max, double layer_thickness) {
  for (auto& p : patches) {
    p.order = order;
    p.passes.resize(static_cast<std::size_t>(p.mesh.V.rows()));
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v)
      p.passes[static_cast<std::size_t>(v)] = p.thickness(v) > tau_max ? static_cast<int>(std::ceil(p.thickness(v) / tau_max)) : 1;
    const double mean = layer_thickness;
    std::vector<double> ht;
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v)
      if (p.on_boundary[static_cast<std::size_t>(v)] && mean > 0) ht.push_back(std::max(0.0, p.thickness(v)) / mean);
    p.ht = Eigen::Map<Eigen::VectorXd>(ht.data(), static_cast<Eigen::Index>(ht.size()));
  }
}

}  // namespace

Decomposition decompose(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                        const DecompositionOptions& o) {
  const bool planar = o.fixed_interval > 0;
  const Eigen::VectorXd height = field.mesh.V.col(2);
  const contours::FieldSurface surface(field.mesh, planar ? height : field.delta, field.normals);
  PrintedPart printed(o.grid);
  {
    // S0, the base: its faces, growing upwards.
    std::vector<int> faces;
    for (std::size_t f = 0; f < field.base.face_is_base.size(); ++f)
      if (field.base.face_is_base[f]) faces.push_back(static_cast<int>(f));
    TriangleMesh base;
    base.V = field.mesh.V;
    base.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (std::size_t i = 0; i < faces.size(); ++i) base.F.row(static_cast<Eigen::Index>(i)) = field.mesh.F.row(faces[i]);
    printed.add_surface(base, Points3(Eigen::RowVector3d::UnitZ().replicate(base.F.rows(), 1)));
  }
  contours::LayerBelow below = contours::base_layer(field.mesh, field.base.l0.data);
  Decomposition d;
  double delta = 0;
  Progress progress(planar ? "planar layers" : "curved layers", static_cast<long>(surface.delta_max * 1000));
  while (true) {
    double interval;
    if (planar) {
      interval = o.fixed_interval;
      if (delta + interval >= surface.delta_max) break;
    } else {
      const auto step = contours::next_level(surface, delta, below, o.choice);
      if (!step) break;
      interval = step->interval;
    }
    LevelRecord record;
    contours::Level level;
    std::vector<LayerPatch> patches;
    bool reached_top = false;
    for (int attempt = 0;; ++attempt) {
      level = contours::make_level(surface, surface.contour(delta + interval), interval, below);
      patches = build_level(level, solid, o);
      measure(patches, printed);
      record.min_thickness = min_thickness(patches);
      if (attempt == 0) record.intersected = record.min_thickness < 0;
      if (planar || record.min_thickness >= o.tau_min || attempt == o.max_rectifications) break;
      // Eq. 11: Δδ' = Δδ · τ_l / τ_min; a layer that dips below what is printed (τ_min <= 0)
      // or nearly touches it grows by at most four times per rebuild.
      const double factor = record.min_thickness > o.tau_min / 4 ? o.tau_min / record.min_thickness : 4.0;
      if (delta + interval * factor >= surface.delta_max) {
        reached_top = true;
        break;
      }
      interval *= factor;
      ++record.rectifications;
    }
    // A level that cannot be made thick enough before δ_max and is thinner than τ_l
    // everywhere prints nothing new (the field running across a flat top, whose layers lie
    // on the top face itself): the decomposition ends below it.
    if (reached_top && max_thickness(patches) < o.tau_min) {
      ++d.dropped_top_levels;
      break;
    }
    if (!planar && record.min_thickness < 0) {
      for (auto& p : patches)
        if (const std::size_t removed = trim_inside_printed(p)) ++d.trimmed_patches, d.trimmed_faces += removed;
      patches.erase(std::remove_if(patches.begin(), patches.end(), [](const LayerPatch& p) { return p.mesh.F.rows() == 0; }),
                    patches.end());
      record.min_thickness = min_thickness(patches);
    }
    record.delta = level.delta;
    record.interval = interval;
    finish(patches, static_cast<int>(d.levels.size()), o.tau_max, planar ? interval : level.mean_thickness);
    for (auto& p : patches) {
      if (p.thickness.size() && p.thickness.minCoeff() < 0) ++d.intersections;
      printed.add_surface(p.mesh, growth_normals(p.mesh, p.growth));
    }
    d.levels.push_back(record);
    below = contours::layer_below(level.contour, level.patches);
    delta = level.delta;
    for (auto& p : patches) d.patches.push_back(std::move(p));
    progress.update(static_cast<long>(delta * 1000));
  }
  return d;
}

}  // namespace isolayer::slice
