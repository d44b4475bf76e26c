#include "decomposition.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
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

// One build of a level: its contour and contour patches (make_level), and its layer patches.
struct Build {
  contours::Level level;
  std::vector<LayerPatch> patches;
};

Build build_at(const contours::FieldSurface& surface, double delta, double interval, const contours::LayerBelow& below,
               const harmonic::SolidClipper& solid, const DecompositionOptions& o) {
  Build b;
  b.level = contours::make_level(surface, surface.contour(delta + interval), interval, below);
  b.patches = build_level(b.level, solid, o);
  return b;
}

// What follows a build of a level if it is accepted: the layer below the next level, and
// the next level's step by Eq. 10 from it (nullopt at the top).
struct Following {
  contours::LayerBelow below;
  std::optional<contours::LevelStep> step;
};

Following following(const contours::FieldSurface& surface, const contours::Level& level,
                    const contours::LevelChoiceOptions& choice) {
  Following f{contours::layer_below(level.contour, level.patches), std::nullopt};
  f.step = contours::next_level(surface, level.delta, f.below, choice);
  return f;
}

// Builds of the next level's first attempt, started on another core while the current level
// is still being built and measured, on the guess that the current build will be accepted
// (it is for 74 of the bunny's 128 builds). A build is a pure function of (δ, Δδ, the layer
// below), so a guess that comes true gives exactly the build the loop would make; one that
// does not is dropped, its errors with it (they would never have happened).
class SpeculativeBuilds {
 public:
  ~SpeculativeBuilds() {
    for (auto& g : guesses_) g->group.wait();
  }
  void start(double delta, double interval, std::function<Build()> build) {
    auto g = std::make_unique<Guess>();
    g->delta = delta, g->interval = interval;
    Guess* raw = g.get();
    raw->group.run([raw, build = std::move(build)] {
      try {
        raw->build = build();
      } catch (...) {
        raw->error = std::current_exception();
      }
    });
    guesses_.push_back(std::move(g));
  }
  // The guessed build for (δ, Δδ) if there is one; guesses from below δ are dropped.
  std::optional<Build> take(double delta, double interval) {
    std::optional<Build> out;
    for (auto& g : guesses_) {
      if (g->delta != delta || g->interval != interval) continue;
      g->group.wait();
      if (g->error) std::rethrow_exception(g->error);
      out = std::move(g->build);
    }
    std::erase_if(guesses_, [&](const std::unique_ptr<Guess>& g) {
      if (g->delta > delta) return false;
      g->group.wait();
      return true;
    });
    return out;
  }

 private:
  struct Guess {
    double delta = 0, interval = 0;
    tbb::task_group group;
    std::optional<Build> build;
    std::exception_ptr error;
  };
  std::vector<std::unique_ptr<Guess>> guesses_;
};

// The printed part at the start: S0, the base faces, growing upwards.
void add_base(PrintedPart& printed, const field::FieldResult& field) {
  std::vector<int> faces;
  for (std::size_t f = 0; f < field.base.face_is_base.size(); ++f)
    if (field.base.face_is_base[f]) faces.push_back(static_cast<int>(f));
  TriangleMesh base;
  base.V = field.mesh.V;
  base.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) base.F.row(static_cast<Eigen::Index>(i)) = field.mesh.F.row(faces[i]);
  printed.add_surface(base, Points3(Eigen::RowVector3d::UnitZ().replicate(base.F.rows(), 1)));
}

// Appends a final level: sub-layer passes and HT, the layers join the printed part.
void accept(Decomposition& d, PrintedPart& printed, LevelRecord record, Build& b, double layer_thickness, double tau_max) {
  finish(b.patches, static_cast<int>(d.levels.size()), tau_max, layer_thickness);
  for (auto& p : b.patches) {
    if (p.thickness.size() && p.thickness.minCoeff() < 0) ++d.intersections;
    printed.add_surface(p.mesh, growth_normals(p.mesh, p.growth));
  }
  d.levels.push_back(record);
  for (auto& p : b.patches) d.patches.push_back(std::move(p));
}

// The planar baseline (Fig. 27): every interval fixed, no Eq. 10 or 11, so every level can
// be built at once (in parallel) before they are measured one by one.
Decomposition decompose_planar(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                               const DecompositionOptions& o) {
  const Eigen::VectorXd height = field.mesh.V.col(2);  // the surface keeps a reference to it
  const contours::FieldSurface surface(field.mesh, height, field.normals);
  std::vector<Build> builds;
  contours::LayerBelow below = contours::base_layer(field.mesh, field.base.l0.data);
  for (double delta = 0; delta + o.fixed_interval < surface.delta_max; delta = builds.back().level.delta) {
    Build b;
    b.level = contours::make_level(surface, surface.contour(delta + o.fixed_interval), o.fixed_interval, below);
    below = contours::layer_below(b.level.contour, b.level.patches);
    builds.push_back(std::move(b));
  }
  parallel_each(
      builds.size(), [&](std::size_t i) { builds[i].patches = build_level(builds[i].level, solid, o); },
      [&](std::size_t i) { return "planar level " + std::to_string(i); });
  PrintedPart printed(o.grid);
  add_base(printed, field);
  Decomposition d;
  Progress progress("planar layers", static_cast<long>(builds.size()));
  for (Build& b : builds) {
    progress.update(static_cast<long>(d.levels.size()));
    measure(b.patches, printed);
    LevelRecord record;
    record.min_thickness = min_thickness(b.patches);
    record.intersected = record.min_thickness < 0;
    record.delta = b.level.delta;
    record.interval = o.fixed_interval;
    accept(d, printed, record, b, o.fixed_interval, o.tau_max);
  }
  return d;
}

}  // namespace

Decomposition decompose(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                        const DecompositionOptions& o) {
  if (o.fixed_interval > 0) return decompose_planar(field, solid, o);
  const contours::FieldSurface surface(field.mesh, field.delta, field.normals);
  PrintedPart printed(o.grid);
  add_base(printed, field);
  contours::LayerBelow below = contours::base_layer(field.mesh, field.base.l0.data);
  Decomposition d;
  double delta = 0;
  SpeculativeBuilds guesses;
  const bool speculate = tbb::this_task_arena::max_concurrency() > 1;
  Progress progress("curved layers", static_cast<long>(surface.delta_max * 1000));
  for (auto step = contours::next_level(surface, delta, below, o.choice); step;) {
    double interval = step->interval;
    LevelRecord record;
    Build b;
    std::shared_ptr<const Following> next;  // of the last build
    bool reached_top = false;
    for (int attempt = 0;; ++attempt) {
      std::optional<Build> guessed = attempt == 0 ? guesses.take(delta, interval) : std::nullopt;
      if (guessed)
        b = std::move(*guessed);
      else
        b.level = contours::make_level(surface, surface.contour(delta + interval), interval, below);
      // The next level's first build, on another core, should this one be accepted as it is;
      // only while this one is built here: after a guessed build the next guess would start
      // barely before it is needed (measured on the bunny: no faster, about 7 % more CPU).
      next = std::make_shared<const Following>(following(surface, b.level, o.choice));
      if (speculate && !guessed && next->step)
        guesses.start(b.level.delta, next->step->interval, [&surface, &solid, &o, next, d0 = b.level.delta] {
          return build_at(surface, d0, next->step->interval, next->below, solid, o);
        });
      if (!guessed) b.patches = build_level(b.level, solid, o);
      measure(b.patches, printed);
      record.min_thickness = min_thickness(b.patches);
      if (attempt == 0) record.intersected = record.min_thickness < 0;
      if (record.min_thickness >= o.tau_min || attempt == o.max_rectifications) break;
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
    if (reached_top && max_thickness(b.patches) < o.tau_min) {
      ++d.dropped_top_levels;
      break;
    }
    if (record.min_thickness < 0) {
      for (auto& p : b.patches)
        if (const std::size_t removed = trim_inside_printed(p)) ++d.trimmed_patches, d.trimmed_faces += removed;
      std::erase_if(b.patches, [](const LayerPatch& p) { return p.mesh.F.rows() == 0; });
      record.min_thickness = min_thickness(b.patches);
    }
    record.delta = b.level.delta;
    record.interval = interval;
    below = next->below;
    delta = b.level.delta;
    step = next->step;
    accept(d, printed, record, b, b.level.mean_thickness, o.tau_max);
    progress.update(static_cast<long>(delta * 1000));
  }
  return d;
}

}  // namespace isolayer::slice
